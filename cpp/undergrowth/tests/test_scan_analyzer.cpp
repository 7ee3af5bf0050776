#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "scan_fixtures.hpp"
#include "undergrowth/scan/scan_analyzer.hpp"

namespace undergrowth::scan {
namespace {

using testing::Beam;
using testing::Scene2D;

constexpr double kSensorX = 0.5;
constexpr double kSensorZ = 1.4;
const Vec3 kSensor{kSensorX, 0.0, kSensorZ};

// The paper's LMS291: 361 beams from straight down to straight up, 0.5 degree apart.
std::vector<Beam> Lms291(const Scene2D& scene, std::uint32_t seed = 1) {
    return scene.Cast(kSensorZ, -90.0, 90.0, 0.5, 40.0, seed);
}

ScanResult Analyze(const std::vector<Beam>& beams, const Config& c = Config()) {
    ScanAnalyzer a(c);
    const auto xyz = testing::ToXyz(beams, kSensorX);
    return a.AnalyzeScan(PointsView::Of(xyz.data(), beams.size()), kSensor);
}

PointClass Label(const ScanResult& r, std::size_t i) { return static_cast<PointClass>(r.label[i]); }

Scene2D Flat() {
    Scene2D s;
    s.Terrain({{-3.0, 0.0}, {40.0, 0.0}});
    return s;
}

TEST(ScanAnalyzer, FlatGroundIsGroundToTheRangeLimit) {
    const auto beams = Lms291(Flat());
    const ScanResult r = Analyze(beams);
    ASSERT_EQ(r.size(), beams.size());
    int judged = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        if (beams[i].s <= 19.9) {
            EXPECT_EQ(Label(r, i), PointClass::kGround) << "s = " << beams[i].s;
            EXPECT_NEAR(r.ground_distance[i], 0.0, 1e-4);
            ++judged;
        } else if (beams[i].s > 20.0) {
            EXPECT_EQ(Label(r, i), PointClass::kUnknown);
            EXPECT_TRUE(std::isnan(r.ground_distance[i]));
        }
    }
    EXPECT_GT(judged, 150);
    // gr_0 first, at the bumper 0.1 m behind the sensor foot, then the representatives.
    ASSERT_GE(r.ground.size(), 2U);
    EXPECT_FLOAT_EQ(r.ground[0].s, -0.1F);
    EXPECT_EQ(r.ground_index[0], -1);
    // The last representative is the farthest ground return within range (the -4 degree beam
    // lands at 20.02 m, just beyond).
    EXPECT_NEAR(r.ground.back().s, kSensorZ / std::tan(4.5 * 3.14159265358979 / 180.0), 1e-3);
}

TEST(ScanAnalyzer, TwentyDegreeRampIsFollowed) {
    Scene2D scene;
    const double t = std::tan(20.0 * 3.14159265358979 / 180.0);
    scene.Terrain({{-3.0, 0.0}, {4.0, 0.0}, {12.0, 8.0 * t}, {40.0, 8.0 * t}});
    const auto beams = Lms291(scene);
    const ScanResult r = Analyze(beams);
    int on_ramp = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        if (beams[i].s > 4.05 && beams[i].s < 11.95) {
            EXPECT_EQ(Label(r, i), PointClass::kGround) << "s = " << beams[i].s;
            ++on_ramp;
        }
    }
    EXPECT_GT(on_ramp, 20);
}

TEST(ScanAnalyzer, GroundReferenceLiesOnThePlaneTheVehicleStandsOn) {
    // RAVON standing on a 25 degree slope, which it climbs (the limit is 45), its origin (the
    // ground between the front wheels) at x = 0. Its mount (0.5 m ahead, 1.4 m up) lies at
    // x = 0.5 cos 25 - 1.4 sin 25, z = 0.5 sin 25 + 1.4 cos 25 in the gravity-aligned frame.
    // On the level, the ground beneath the bumper (x = 0.4) would lie at the origin's height,
    // 0.19 m below the slope: the first ground return the climb limit lets the surface reach
    // lies 0.35 m higher, and the slope between stands above the surface as an obstacle at
    // the bumper. On the vehicle's plane, trusted within the ground band (0.1 m), gr_0 lies
    // 0.1 m up, and all of the slope is ground.
    const double deg = 3.14159265358979 / 180.0;
    const double slope = std::tan(25.0 * deg);
    const double foot = 0.5 * std::cos(25.0 * deg) - 1.4 * std::sin(25.0 * deg);
    const double height = 0.5 * std::sin(25.0 * deg) + 1.4 * std::cos(25.0 * deg);
    Scene2D scene;  // s from the sensor foot
    scene.Terrain({{-3.0 - foot, -3.0 * slope}, {40.0, (40.0 + foot) * slope}});
    const auto beams = scene.Cast(height, -90.0, 90.0, 0.5, 40.0, 1);
    const auto xyz = testing::ToXyz(beams, foot);
    const Vec3 sensor{foot, 0.0, height};
    const auto ahead = [&](std::size_t i) {  // from the bumper 5 m on
        return xyz[3 * i] > 0.41 && xyz[3 * i] < 5.0;
    };
    ScanAnalyzer a{Config()};
    const ScanResult level = a.AnalyzeScan(PointsView::Of(xyz.data(), beams.size()), sensor);
    int raised = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        raised += ahead(i) && level.obstacle[i] != static_cast<std::uint8_t>(Obstacle::kNone);
    }
    EXPECT_GT(raised, 5) << "the scene no longer tests the ground reference";
    a.SetFootprintPlane(slope, 0.0);
    const ScanResult r = a.AnalyzeScan(PointsView::Of(xyz.data(), beams.size()), sensor);
    ASSERT_FALSE(r.ground.empty());
    EXPECT_NEAR(r.ground[0].z, 0.1, 1e-6);  // gr_0, at the bumper: 0.4 tan 25 = 0.19, clamped
    int ground = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        if (!ahead(i)) continue;
        EXPECT_EQ(Label(r, i), PointClass::kGround) << "x = " << xyz[3 * i];
        EXPECT_EQ(r.obstacle[i], static_cast<std::uint8_t>(Obstacle::kNone));
        ++ground;
    }
    EXPECT_GT(ground, 30);
    // The plane is the caller's to give, and must be finite.
    EXPECT_THROW(a.SetFootprintPlane(NAN, 0.0), std::invalid_argument);
    EXPECT_THROW(a.SetFootprintPlane(0.0, INFINITY), std::invalid_argument);
}

TEST(ScanAnalyzer, AFootprintPlaneTiltedByAWheelOnARockIsTrustedWithinTheGroundBand) {
    // Level ground, but the plane says 29 degrees nose-down (a front wheel off a step's edge,
    // as on a simulated trail): gr_0 would lie 0.22 m below the ground at the bumper, and the
    // ground ahead falls steeply from it. Within the ground band it stays ground.
    const auto beams = Lms291(Flat());
    const auto xyz = testing::ToXyz(beams, kSensorX);
    ScanAnalyzer a{Config()};
    a.SetFootprintPlane(-std::tan(29.0 * 3.14159265358979 / 180.0), 0.0);
    const ScanResult r = a.AnalyzeScan(PointsView::Of(xyz.data(), beams.size()), kSensor);
    ASSERT_FALSE(r.ground.empty());
    EXPECT_NEAR(r.ground[0].z, -0.1, 1e-6);
    for (std::size_t i = 0; i < beams.size(); ++i) {
        if (beams[i].s > 19.9) continue;
        EXPECT_EQ(Label(r, i), PointClass::kGround) << "s = " << beams[i].s;
        EXPECT_EQ(r.critical[i], 0) << "s = " << beams[i].s;
    }
}

TEST(ScanAnalyzer, SeventyDegreeWallIsNotGround) {
    Scene2D scene;
    const double t = std::tan(70.0 * 3.14159265358979 / 180.0);
    scene.Terrain({{-3.0, 0.0}, {6.0, 0.0}, {6.0 + 3.0 / t, 3.0}, {40.0, 3.0}});
    const auto beams = Lms291(scene);
    const ScanResult r = Analyze(beams);
    int far = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        if (beams[i].s < 5.9) EXPECT_EQ(Label(r, i), PointClass::kGround);
        if (beams[i].z > 0.15 && beams[i].z < 2.0) {
            EXPECT_NE(Label(r, i), PointClass::kGround) << "z = " << beams[i].z;
            far += Label(r, i) == PointClass::kFarGround;
        }
    }
    EXPECT_GT(far, 5);
}

TEST(ScanAnalyzer, BoxFaceStandsOutAndGroundBehindIsFound) {
    Scene2D scene = Flat();
    scene.Box(5.0, 5.5, 0.0, 0.6, 1);
    const auto beams = Lms291(scene);
    const ScanResult r = Analyze(beams);
    int face = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        if (beams[i].tag == 1 && beams[i].z > 0.35 && beams[i].s < 5.01) {
            EXPECT_EQ(Label(r, i), PointClass::kFarGround) << "z = " << beams[i].z;
            ++face;
        }
        if (beams[i].tag == 0 && beams[i].s > 8.0 && beams[i].s < 19.0) {
            EXPECT_EQ(Label(r, i), PointClass::kGround);
        }
    }
    EXPECT_GT(face, 3);
}

TEST(ScanAnalyzer, OverhangAboveTheRobotIsSky) {
    Scene2D scene = Flat();
    scene.Add(4.0, 2.6, 7.0, 2.6, 1);  // a branch 2.6 m up, above the 2.0 m robot
    const auto beams = Lms291(scene);
    const ScanResult r = Analyze(beams);
    int sky = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        if (beams[i].tag == 1) {
            EXPECT_EQ(Label(r, i), PointClass::kSky);
            ++sky;
        } else if (beams[i].s < 19.0) {
            EXPECT_EQ(Label(r, i), PointClass::kGround);
        }
    }
    EXPECT_GT(sky, 5);
}

TEST(ScanAnalyzer, GroundIsFoundBeneathGrass) {
    Scene2D scene = Flat();
    scene.Volume(3.0, 12.0, 0.0, 0.5, 1.0, 1);  // 0.5 m grass
    const auto beams = Lms291(scene, 7);
    const ScanResult r = Analyze(beams);
    int grass = 0;
    int ground_in_grass = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        if (beams[i].s < 3.0 || beams[i].s > 12.0) continue;
        if (beams[i].tag == 1 && beams[i].z > 0.15 && beams[i].s < 6.0) {
            EXPECT_NE(Label(r, i), PointClass::kGround);
            EXPECT_NE(Label(r, i), PointClass::kBeneathGround);
            ++grass;
        }
        if (beams[i].tag == 0) {
            EXPECT_EQ(Label(r, i), PointClass::kGround);
            ++ground_in_grass;
        }
    }
    EXPECT_GT(grass, 10);
    EXPECT_GT(ground_in_grass, 5);
    // Wherever beams reach the ground on both sides within 0.6 m, the surface is on the ground
    // (where the grass is opaque for metres, nothing in one scan tells grass from a hump).
    int checked = 0;
    for (const PlanePoint& g : r.ground) {
        bool before = false;
        bool after = false;
        for (const Beam& b : beams) {
            if (b.tag != 0) continue;
            before |= b.s <= g.s && b.s > g.s - 0.6;
            after |= b.s >= g.s && b.s < g.s + 0.6;
        }
        if (!before || !after) continue;
        EXPECT_LT(std::abs(g.z), 0.1F) << "s = " << g.s;
        ++checked;
    }
    EXPECT_GT(checked, 8);
}

TEST(ScanAnalyzer, DitchFloorIsUnseenAndTheSurfaceDipsIntoIt) {
    Scene2D scene;
    scene.Terrain({{-3.0, 0.0}, {6.0, 0.0}, {6.0, -1.0}, {7.2, -1.0}, {7.2, 0.0}, {40.0, 0.0}});
    const auto beams = Lms291(scene);
    const ScanResult r = Analyze(beams);
    for (std::size_t i = 0; i < beams.size(); ++i) {
        EXPECT_GT(beams[i].z, -0.5);  // the floor 1 m down is shadowed by the near edge
        if (beams[i].s < 5.9 || (beams[i].s > 8.0 && beams[i].s < 19.0)) {
            EXPECT_EQ(Label(r, i), PointClass::kGround) << "s = " << beams[i].s;
        }
    }
    // No ground node inside the ditch's unseen floor: the surface jumps the gap.
    for (std::size_t k = 1; k < r.ground.size(); ++k) {
        EXPECT_FALSE(r.ground[k].s > 6.05F && r.ground[k].s < 7.15F);
    }
}

TEST(ScanAnalyzer, SinglePointAndEmptyInput) {
    ScanAnalyzer a{Config()};
    const double one[] = {3.0, 0.0, 0.0};
    ScanResult r = a.AnalyzeScan(PointsView::Of(one, 1), kSensor);
    ASSERT_EQ(r.size(), 1U);
    EXPECT_EQ(Label(r, 0), PointClass::kGround);
    r = a.AnalyzeScan(PointsView::Of(one, 0), kSensor);
    EXPECT_EQ(r.size(), 0U);
    r = a.AnalyzeCloud(PointsView{}, kSensor);
    EXPECT_EQ(r.size(), 0U);
    EXPECT_TRUE(r.ground.empty());
}

TEST(ScanAnalyzer, ShuffledAndDuplicatedPointsGetTheSameLabels) {
    Scene2D scene = Flat();
    scene.Box(5.0, 5.5, 0.0, 0.6, 1);
    scene.Volume(8.0, 12.0, 0.0, 0.4, 1.5, 2);
    const auto beams = Lms291(scene, 11);
    const ScanResult base = Analyze(beams);

    std::vector<std::size_t> perm(beams.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(5));
    std::vector<Beam> shuffled;
    for (std::size_t k : perm) shuffled.push_back(beams[k]);
    const ScanResult rs = Analyze(shuffled);
    for (std::size_t j = 0; j < perm.size(); ++j) EXPECT_EQ(rs.label[j], base.label[perm[j]]);

    std::vector<Beam> twice = beams;
    twice.insert(twice.end(), beams.begin(), beams.end());
    const ScanResult rd = Analyze(twice);
    for (std::size_t i = 0; i < beams.size(); ++i) {
        EXPECT_EQ(rd.label[i], base.label[i]);
        EXPECT_EQ(rd.label[i + beams.size()], base.label[i]);
    }
}

TEST(ScanAnalyzer, NanRowsAreUnknownAndTheRestAsIfTheyWereAbsent) {
    const auto beams = Lms291(Flat());
    const ScanResult base = Analyze(beams);
    auto xyz = testing::ToXyz(beams, kSensorX);
    std::vector<double> with_nan;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        with_nan.insert(with_nan.end(), xyz.begin() + 3 * i, xyz.begin() + 3 * i + 3);
        with_nan.insert(with_nan.end(),
                        {std::nan(""), 1.0, std::numeric_limits<double>::infinity()});
    }
    ScanAnalyzer a{Config()};
    const ScanResult r = a.AnalyzeScan(PointsView::Of(with_nan.data(), 2 * beams.size()), kSensor);
    for (std::size_t i = 0; i < beams.size(); ++i) {
        EXPECT_EQ(r.label[2 * i], base.label[i]);
        EXPECT_EQ(r.label[2 * i + 1], static_cast<std::uint8_t>(PointClass::kUnknown));
        EXPECT_TRUE(std::isnan(r.ground_distance[2 * i + 1]));
    }
}

TEST(ScanAnalyzer, NonFiniteSensorIsRejected) {
    ScanAnalyzer a{Config()};
    const double one[] = {3.0, 0.0, 0.0};
    EXPECT_THROW(a.AnalyzeScan(PointsView::Of(one, 1), {0.0, std::nan(""), 1.0}),
                 std::invalid_argument);
    EXPECT_THROW(a.AnalyzeCloud(PointsView::Of(one, 1), {INFINITY, 0.0, 1.0}),
                 std::invalid_argument);
}

TEST(ScanAnalyzer, InvalidConfigIsRejectedWithTheKey) {
    Config c;
    c.vehicle.climb_limit_deg = 95.0;
    try {
        ScanAnalyzer a(c);
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("vehicle.climb_limit_deg"), std::string::npos);
    }
}

TEST(ScanAnalyzer, StridedColumnMajorInputReadsTheSamePoints) {
    const auto beams = Lms291(Flat());
    const ScanResult base = Analyze(beams);
    const auto xyz = testing::ToXyz(beams, kSensorX);
    std::vector<float> cm(xyz.size());  // column-major float32: x..., y..., z...
    const std::size_t n = beams.size();
    for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) cm[k * n + i] = static_cast<float>(xyz[3 * i + k]);
    }
    PointsView v{cm.data(), nullptr, n, 1, static_cast<std::int64_t>(n)};
    ScanAnalyzer a{Config()};
    const ScanResult r = a.AnalyzeScan(v, kSensor);
    EXPECT_EQ(r.label, base.label);
}

// Two vertical scans at yaw 0 and 40 degrees in one cloud: each column analysed on its own.
class CloudTest : public ::testing::Test {
protected:
    void SetUp() override {
        Scene2D a = Flat();
        a.Box(5.0, 5.5, 0.0, 0.6, 1);
        Scene2D b = Flat();
        b.Add(4.0, 2.6, 7.0, 2.6, 1);
        beams_a_ = Lms291(a);
        beams_b_ = Lms291(b);
        const auto xa = testing::ToXyz(beams_a_, kSensorX, 0.0);
        const auto xb = testing::ToXyz(beams_b_, kSensorX, 40.0 * 3.14159265358979 / 180.0);
        xyz_ = xa;
        xyz_.insert(xyz_.end(), xb.begin(), xb.end());
        ids_.assign(beams_a_.size(), 7);
        ids_.insert(ids_.end(), beams_b_.size(), 3);
    }
    std::vector<Beam> beams_a_, beams_b_;
    std::vector<double> xyz_;
    std::vector<std::int32_t> ids_;
};

TEST_F(CloudTest, GivenColumnsMatchSingleScans) {
    ScanAnalyzer an{Config()};
    const std::size_t n = ids_.size();
    ColumnsView cols{ids_.data(), n, 1};
    const ScanResult r = an.AnalyzeCloud(PointsView::Of(xyz_.data(), n), kSensor, &cols);
    const auto xb = testing::ToXyz(beams_b_, kSensorX, 40.0 * 3.14159265358979 / 180.0);
    const ScanResult ra = Analyze(beams_a_);
    const ScanResult rb = an.AnalyzeScan(PointsView::Of(xb.data(), beams_b_.size()), kSensor);
    for (std::size_t i = 0; i < beams_a_.size(); ++i) {
        EXPECT_EQ(r.label[i], ra.label[i]);
        if (ra.label[i] != static_cast<std::uint8_t>(PointClass::kUnknown)) {
            EXPECT_EQ(r.column[i], 7);
        }
    }
    for (std::size_t i = 0; i < beams_b_.size(); ++i) {
        EXPECT_EQ(r.label[beams_a_.size() + i], rb.label[i]);
    }
    // Ground nodes come per column in ascending column id.
    EXPECT_EQ(r.ground_column.front(), 3);
    EXPECT_EQ(r.ground_column.back(), 7);
}

TEST_F(CloudTest, AzimuthBinningSeparatesTheScans) {
    ScanAnalyzer an{Config()};
    const std::size_t n = ids_.size();
    const ScanResult r = an.AnalyzeCloud(PointsView::Of(xyz_.data(), n), kSensor, nullptr);
    const ScanResult ra = Analyze(beams_a_);
    std::size_t agree = 0;
    std::size_t judged = 0;
    for (std::size_t i = 0; i < beams_a_.size(); ++i) {
        if (ra.label[i] == static_cast<std::uint8_t>(PointClass::kUnknown)) continue;
        ++judged;
        agree += r.label[i] == ra.label[i];
    }
    // Points straight below the sensor fall into arbitrary bins; the rest agree.
    EXPECT_GT(static_cast<double>(agree) / judged, 0.95);
    for (std::size_t i = 0; i < beams_b_.size(); ++i) {
        if (beams_b_[i].tag == 1) {
            EXPECT_EQ(r.label[beams_a_.size() + i], static_cast<std::uint8_t>(PointClass::kSky));
        }
    }
}

TEST_F(CloudTest, MismatchedColumnLengthIsRejected) {
    ScanAnalyzer an{Config()};
    ColumnsView cols{ids_.data(), ids_.size() - 1, 1};
    EXPECT_THROW(an.AnalyzeCloud(PointsView::Of(xyz_.data(), ids_.size()), kSensor, &cols),
                 std::invalid_argument);
}

TEST(ScanAnalyzer, HugeColumnIdsAreGroupedBySorting) {
    const auto beams = Lms291(Flat());
    const auto xyz = testing::ToXyz(beams, kSensorX);
    std::vector<std::int32_t> ids(beams.size(), 2000000000);
    ids[0] = -2000000000;
    ScanAnalyzer an{Config()};
    ColumnsView cols{ids.data(), ids.size(), 1};
    const ScanResult r = an.AnalyzeCloud(PointsView::Of(xyz.data(), beams.size()), kSensor, &cols);
    const ScanResult base = Analyze(beams);
    for (std::size_t i = 1; i < beams.size(); ++i) {
        if (beams[i].s > 0.2) EXPECT_EQ(r.label[i], base.label[i]);
    }
}

}  // namespace
}  // namespace undergrowth::scan
