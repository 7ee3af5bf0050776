// Roughness, negative obstacles and steps (paper Sec. V-C).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scene_helpers.hpp"

namespace undergrowth::testing {
namespace {

Scene2D Bumpy(double sigma, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> z(0.0, sigma);
    std::vector<std::pair<double, double>> nodes{{-3.0, 0.0}, {1.5, 0.0}};
    for (double s = 1.8; s < 40.0; s += 0.3) nodes.push_back({s, z(rng)});
    Scene2D scene;
    scene.Terrain(nodes);
    return scene;
}

double MeanVariance(const scan::ScanResult& r) {
    double sum = 0.0;
    for (const auto& w : r.roughness) sum += w.variance;
    return r.roughness.empty() ? 0.0 : sum / static_cast<double>(r.roughness.size());
}

TEST(Terrain, RoughnessIsOrderedByTheBumpiness) {
    const double smooth = MeanVariance(Look(FlatScene(), Lms291Beams()).result);
    const double mild = MeanVariance(Look(Bumpy(0.03, 4), Lms291Beams()).result);
    const double rough = MeanVariance(Look(Bumpy(0.08, 4), Lms291Beams()).result);
    EXPECT_LT(smooth, 1e-8);
    EXPECT_LT(smooth, mild);
    EXPECT_LT(mild, rough);
}

TEST(Terrain, RoughnessWindowsSpanOneVehicleLengthAndOverlap) {
    const auto r = Look(Bumpy(0.05, 2), Lms291Beams()).result;
    ASSERT_GE(r.roughness.size(), 4U);
    for (std::size_t k = 0; k < r.roughness.size(); ++k) {
        EXPECT_LE(r.roughness[k].s_end - r.roughness[k].s_begin, 2.4F + 1e-5F);
        if (k == 0) continue;
        const float step = r.roughness[k].s_begin - r.roughness[k - 1].s_begin;
        EXPECT_GT(step, 0.0F);
        if (std::abs(step - 1.2F) < 1e-3F) {  // neighbouring windows overlap by half
            EXPECT_NEAR(r.roughness[k - 1].s_end - r.roughness[k].s_begin, 1.2F, 1e-3F);
        }
    }
}

// A ditch 1.5 m wide and 0.8 m deep, 5 m and 8 m ahead: NEGATIVE for a line and a
// multi-beam scanner. At 8 m the beam over its rim falls at 10 degrees, under
// terrain.hole_depression_deg (12): there the far wall, seen back up at the approach's level,
// makes the gap a hole.
TEST(Terrain, WideDitchIsNegativeForLineAndMultiBeamScanners) {
    for (const double at : {5.0, 8.0}) {
        Scene2D scene;
        scene.Terrain(
            {{-3.0, 0.0}, {at, 0.0}, {at, -0.8}, {at + 1.5, -0.8}, {at + 1.5, 0.0}, {60.0, 0.0}});
        for (const auto& beams : {Lms291Beams(), Hdl64Beams()}) {
            const Seen seen = Look(scene, beams);
            int wall = 0;
            for (std::size_t i = 0; i < seen.beams.size(); ++i) {
                const Beam& b = seen.beams[i];
                if (b.s > at + 1.45 && b.s < at + 1.55 && b.z < -0.05) {
                    EXPECT_EQ(seen.result.obstacle[i],
                              static_cast<std::uint8_t>(Obstacle::kNegative))
                        << at;
                    EXPECT_EQ(seen.result.critical[i], 1);
                    ++wall;
                }
                if (b.s < at - 1.0 || b.s > at + 2.5) EXPECT_EQ(seen.result.critical[i], 0) << at;
            }
            EXPECT_GE(wall, 1);
        }
    }
}

// A drop-off 0.8 m down, with no far side: a hole where the beam over its edge falls steeply
// (5 m ahead, 16 degrees); 9 m ahead, at 9 degrees, the drop alone is no proof (it is what a
// meadow's edge shows, below), and only the paper's rule at any angle calls it one.
TEST(Terrain, ADropOffIsAHoleWhereItsEdgeIsSeenSteeply) {
    Config any_angle;
    any_angle.terrain.hole_depression_deg = 0.0;
    for (const double at : {5.0, 9.0}) {
        Scene2D scene;
        scene.Terrain({{-3.0, 0.0}, {at, 0.0}, {at, -0.8}, {60.0, -0.8}});
        for (const bool paper : {false, true}) {
            const Seen seen = Look(scene, Lms291Beams(), 1, paper ? any_angle : Config());
            int edge = 0;
            for (std::size_t i = 0; i < seen.beams.size(); ++i) {
                const Beam& b = seen.beams[i];
                if (b.s > at - 0.6 && b.s <= at && b.z > -0.05) {
                    edge +=
                        seen.result.obstacle[i] == static_cast<std::uint8_t>(Obstacle::kNegative);
                }
            }
            EXPECT_EQ(edge > 0, at < 6.0 || paper) << at << " " << paper;
        }
    }
}

// A slope 9 degrees down from 1.5 m ahead, dropping off 0.8 m, with no far side. Measured from
// the horizon, the beam over the edge falls steeply both 4 m and 11 m ahead (24 and 15
// degrees); to the slope it meets the ground at 15 and 6 degrees. 11 m ahead that is as
// grazing as 14 m ahead on the flat, where a drop alone proves no hole; 4 m ahead it is one.
TEST(Terrain, OnASlopeDownTheAngleToTheGroundJudgesADropOff) {
    const double fall = std::tan(9.0 * M_PI / 180.0);
    Config any_angle;
    any_angle.terrain.hole_depression_deg = 0.0;
    for (const double at : {4.0, 11.0}) {
        const double z = -fall * (at - 1.5);
        Scene2D scene;
        scene.Terrain({{-3.0, 0.0},
                       {1.5, 0.0},
                       {at, z},
                       {at, z - 0.8},
                       {60.0, z - 0.8 - fall * (60.0 - at)}});
        for (const bool paper : {false, true}) {
            const Seen seen = Look(scene, Lms291Beams(), 1, paper ? any_angle : Config());
            int edge = 0;
            for (std::size_t i = 0; i < seen.beams.size(); ++i) {
                const Beam& b = seen.beams[i];
                if (b.s > at - 0.6 && b.s <= at && b.z > z - 0.05) {
                    edge +=
                        seen.result.obstacle[i] == static_cast<std::uint8_t>(Obstacle::kNegative);
                }
            }
            EXPECT_EQ(edge > 0, at < 6.0 || paper) << at << " " << paper;
        }
    }
}

// A dense meadow of 0.5 m grass ending 11 m ahead: seen from afar, the surface rides on the grass
// tops, and the beam over the meadow's edge falls 0.5 m to the bare ground beyond, as over a
// ditch's rim. At that grazing angle (6 degrees), with no far side seen back up at the
// tops' level, it is no hole; the paper's rule at any angle took it for one.
TEST(Terrain, TheFarEdgeOfAMeadowIsNoHole) {
    Config any_angle;
    any_angle.terrain.hole_depression_deg = 0.0;
    int paper_negative = 0;
    for (std::uint32_t seed = 1; seed <= 5; ++seed) {
        Scene2D scene = FlatScene();
        scene.Volume(0.6, 11.0, 0.0, 0.5, 4.0, 2);
        for (const bool paper : {false, true}) {
            const Seen seen = Look(scene, Lms291Beams(), seed, paper ? any_angle : Config());
            int negative = 0;
            for (std::size_t i = 0; i < seen.beams.size(); ++i) {
                negative +=
                    seen.result.obstacle[i] == static_cast<std::uint8_t>(Obstacle::kNegative);
            }
            if (paper) {
                paper_negative += negative;
            } else {
                EXPECT_EQ(negative, 0) << seed;
            }
        }
    }
    EXPECT_GT(paper_negative, 0);  // the scene shows what the rule is for
}

// A ditch in grass, 1.3 m wide and 0.85 m deep, right ahead: the grass at its rim stands
// between the rim's last ground return and the floor seen behind it, which made the gap a
// shadow the grass cast; the far wall then read as a TACTILE rock. No shadow reaches below
// the ground: a return deeper under the approach than the wheels step down is a hole's
// floor. Without the ditch, the grass's shadow is no hole.
TEST(Terrain, DitchInGrassWhoseFloorIsSeenIsNegative) {
    auto grass = [](Scene2D* scene, bool ditch) {
        scene->Volume(0.6, 1.5, 0.0, 0.5, 1.0, 2);  // the simulator's grass density
        if (ditch) scene->Volume(1.5, 2.8, -0.85, -0.35, 1.0, 2);
        scene->Volume(ditch ? 2.8 : 1.5, 8.0, 0.0, 0.5, 1.0, 2);
    };
    Scene2D scene;
    scene.Terrain({{-3.0, 0.0}, {1.5, 0.0}, {1.5, -0.85}, {2.8, -0.85}, {2.8, 0.0}, {60.0, 0.0}});
    grass(&scene, true);
    Scene2D meadow = FlatScene();
    grass(&meadow, false);
    // Grass on a 6 degree downhill: the ground ahead lies ever lower than any seen before, but
    // not under the approach's line.
    Scene2D downhill;
    const double fall = std::tan(6.0 * 3.14159265358979 / 180.0);
    downhill.Terrain({{-3.0, 0.0}, {0.6, 0.0}, {60.0, -fall * 59.4}});
    for (double s0 = 0.6; s0 < 16.0; s0 += 0.3) {
        const double z0 = -fall * (s0 + 0.3 - 0.6);
        downhill.Volume(s0, s0 + 0.3, z0, -fall * (s0 - 0.6) + 0.5, 1.0, 2);
    }
    int seen_floor = 0;  // drives whose beams reached the floor through the grass
    for (std::uint32_t seed = 1; seed <= 12; ++seed) {
        const Seen seen = Look(scene, Lms291Beams(), seed);
        int floor = 0;
        int wall = 0;
        for (std::size_t i = 0; i < seen.beams.size(); ++i) {
            const Beam& b = seen.beams[i];
            const bool negative =
                seen.result.obstacle[i] == static_cast<std::uint8_t>(Obstacle::kNegative);
            if (b.tag != 2 && b.z < -0.8) {
                EXPECT_TRUE(negative) << "floor at " << b.s << " seed " << seed;
                ++floor;
            }
            if (b.tag != 2 && b.s > 2.75 && b.z < -0.05) wall += negative;
            if (b.s < 1.0) EXPECT_EQ(seen.result.critical[i], 0) << b.s;
        }
        if (floor > 0) EXPECT_GE(wall, 5) << "seed " << seed;
        seen_floor += floor > 0;
        const Seen flat = Look(meadow, Lms291Beams(), seed);
        for (std::size_t i = 0; i < flat.beams.size(); ++i) {
            if (flat.beams[i].s > 6.0) continue;  // (the grass's far end is another matter)
            EXPECT_NE(flat.result.obstacle[i], static_cast<std::uint8_t>(Obstacle::kNegative))
                << flat.beams[i].s;
        }
        const Seen down = Look(downhill, Lms291Beams(), seed);
        for (std::size_t i = 0; i < down.beams.size(); ++i) {
            if (down.beams[i].s > 10.0) continue;  // (farther: docs/control.md, weak spots)
            EXPECT_NE(down.result.obstacle[i], static_cast<std::uint8_t>(Obstacle::kNegative))
                << "downhill " << down.beams[i].s << " seed " << seed;
        }
    }
    EXPECT_GE(seen_floor, 2);
}

TEST(Terrain, VisibleFloorOfAShallowWideDipIsGround) {
    Scene2D scene;  // 25 cm deep, 4 m wide, gentle flanks: drivable
    scene.Terrain({{-3.0, 0.0}, {6.0, 0.0}, {7.0, -0.25}, {9.0, -0.25}, {10.0, 0.0}, {60.0, 0.0}});
    const Seen seen = Look(scene, Lms291Beams());
    for (std::size_t i = 0; i < seen.beams.size(); ++i) {
        EXPECT_EQ(seen.result.critical[i], 0) << seen.beams[i].s;
    }
}

TEST(Terrain, VisibleDescentSteeperThanTheLimitIsNegative) {
    // 25 degrees down from 1.5 m to 3.5 m: steeper than the beams? No, the sensor sees it.
    Scene2D scene;
    const double drop = 2.0 * std::tan(25.0 * 3.14159265358979 / 180.0);
    scene.Terrain({{-3.0, 0.0}, {1.5, 0.0}, {3.5, -drop}, {60.0, -drop}});
    Config c;
    c.vehicle.descent_limit_deg = 20.0;  // a robot that may only descend 20 degrees
    const Seen strict = Look(scene, Lms291Beams(), 1, c);
    int negative = 0;
    for (std::size_t i = 0; i < strict.beams.size(); ++i) {
        if (strict.beams[i].s > 1.7 && strict.beams[i].s < 3.3) {
            negative += strict.result.obstacle[i] == static_cast<std::uint8_t>(Obstacle::kNegative);
        }
    }
    EXPECT_GT(negative, 5);
    const Seen ravon = Look(scene, Lms291Beams());  // RAVON descends 45 degrees
    for (std::uint8_t o : ravon.result.obstacle) {
        EXPECT_NE(o, static_cast<std::uint8_t>(Obstacle::kNegative));
    }
}

TEST(Terrain, DropHiddenBehindAnEdgeIsTreatedAsAHole) {
    // 31 degrees down 1.2 m: steeper than the beams, so the slope itself is never seen.
    Scene2D scene;
    scene.Terrain({{-3.0, 0.0}, {5.0, 0.0}, {7.0, -1.2}, {60.0, -1.2}});
    const Seen seen = Look(scene, Lms291Beams());
    int negative = 0;
    for (std::uint8_t o : seen.result.obstacle) {
        negative += o == static_cast<std::uint8_t>(Obstacle::kNegative);
    }
    EXPECT_GT(negative, 0);
}

TEST(Terrain, LedgeUpIsAStepAndTheGroundAboveIsGround) {
    Scene2D scene;
    scene.Terrain({{-3.0, 0.0}, {7.0, 0.0}, {7.0, 0.45}, {60.0, 0.45}});
    for (const auto& beams : {Lms291Beams(), Hdl64Beams()}) {
        const Seen seen = Look(scene, beams);
        int step = 0;
        for (std::size_t i = 0; i < seen.beams.size(); ++i) {
            const Beam& b = seen.beams[i];
            if (std::abs(b.s - 7.0) < 0.02 && b.z > 0.15 && b.z < 0.4) {
                EXPECT_EQ(seen.result.obstacle[i], static_cast<std::uint8_t>(Obstacle::kStep));
                ++step;
            }
            if (b.s > 7.6 && b.s < 19.0) {
                EXPECT_EQ(seen.result.label[i], static_cast<std::uint8_t>(PointClass::kGround));
            }
        }
        EXPECT_GE(step, 1);
    }
}

TEST(Terrain, ClimbableStepIsNoStep) {
    Scene2D scene;  // 0.2 m: below RAVON's 0.3 m max_step
    scene.Terrain({{-3.0, 0.0}, {7.0, 0.0}, {7.0, 0.2}, {60.0, 0.2}});
    const Seen seen = Look(scene, Lms291Beams());
    for (std::uint8_t c : seen.result.critical) EXPECT_EQ(c, 0);
}

}  // namespace
}  // namespace undergrowth::testing
