// Vegetation discrimination by shadow and penetration (paper Sec. V-B), through the analyzer,
// on scenes with other sizes and places than the Python fixtures.
#include <gtest/gtest.h>

#include "scene_helpers.hpp"

namespace undergrowth::testing {
namespace {

TEST(Vegetation, BoxThatShadowsTheGroundIsTactileNotVegetation) {
    Scene2D scene = FlatScene();
    scene.Box(7.0, 7.4, 0.0, 0.5, 1);  // 0.5 m rock at 7 m
    for (const auto& beams : {Lms291Beams(), Hdl64Beams()}) {
        const Seen seen = Look(scene, beams);
        EXPECT_GE(seen.Share(1, Obstacle::kTactile, 0.15), 0.9);
        EXPECT_EQ(seen.Share(1, Obstacle::kVegetation, 0.15), 0.0);
        EXPECT_EQ(seen.CriticalOf(0) + seen.CriticalOf(1), 0);
    }
}

TEST(Vegetation, PenetrableGrassIsVegetationWithTheGroundBeneath) {
    Scene2D scene = FlatScene();
    scene.Volume(3.0, 12.0, 0.0, 0.5, 1.0, 2);  // 0.5 m grass, 1 m^-1
    double veg = 0.0;
    int runs = 0;
    for (std::uint32_t seed = 1; seed <= 8; ++seed) {
        const Seen seen = Look(scene, Lms291Beams(), seed);
        EXPECT_EQ(seen.CriticalOf(2), 0) << "seed " << seed;
        // Within 6.5 m beams reach the ground through the grass; beyond, it stops them all and
        // looks solid to one scan (creep and test with the bumper: TACTILE, never critical).
        int near = 0;
        int near_veg = 0;
        for (std::size_t i = 0; i < seen.beams.size(); ++i) {
            if (seen.beams[i].tag != 2 || seen.beams[i].z < 0.15 || seen.beams[i].s > 6.5) continue;
            ++near;
            near_veg += seen.result.obstacle[i] == static_cast<std::uint8_t>(Obstacle::kVegetation);
        }
        if (near > 0) {
            veg += static_cast<double>(near_veg) / near;
            ++runs;
        }
        for (std::size_t i = 0; i < seen.beams.size(); ++i) {
            if (seen.beams[i].tag == 0 && seen.beams[i].s > 3.0 && seen.beams[i].s < 12.0) {
                EXPECT_EQ(seen.result.label[i], static_cast<std::uint8_t>(PointClass::kGround));
            }
        }
    }
    ASSERT_GT(runs, 4);
    EXPECT_GE(veg / runs, 0.6);  // the rest TACTILE where a stretch stops every beam
}

TEST(Vegetation, DenseBushIsNotCalledVegetationBySingleScanEvidence) {
    // A bush that stops every beam shadows like a solid: the scan alone cannot call it
    // vegetation; it may be tested with the bumper (TACTILE), never ignored.
    Scene2D scene = FlatScene();
    scene.Volume(6.0, 7.5, 0.0, 1.2, 40.0, 3);
    const Seen seen = Look(scene, Lms291Beams());
    EXPECT_GE(seen.Share(3, Obstacle::kTactile, 0.35, 1.9), 0.9);
}

TEST(Vegetation, GivenBeamSpacingGivesTheSameVerdictAsTheEstimate) {
    Scene2D scene = FlatScene();
    scene.Box(7.0, 7.4, 0.0, 0.5, 1);
    Config given;
    given.vegetation.beam_spacing_deg = 0.5;
    const Seen a = Look(scene, Lms291Beams());
    const Seen b = Look(scene, Lms291Beams(), 1, given);
    EXPECT_EQ(a.result.obstacle, b.result.obstacle);
}

}  // namespace
}  // namespace undergrowth::testing
