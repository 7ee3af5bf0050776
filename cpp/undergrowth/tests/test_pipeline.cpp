#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "scene_helpers.hpp"
#include "undergrowth/pipeline/pipeline.hpp"

namespace undergrowth {
namespace {

using testing::Beam;
using testing::Scene2D;

// One vertical scan of a scene, as the sensor sees it (sensor frame: x forward, z up).
std::vector<double> SensorFrame(const std::vector<Beam>& beams) {
    std::vector<double> xyz;
    for (const Beam& b : beams) xyz.insert(xyz.end(), {b.s, 0.0, b.z - testing::kMountZ});
    return xyz;
}

TEST(Pipeline, RejectsPosesThatAreNotRigid) {
    Pipeline p{Config()};
    const double pt[] = {3.0, 0.0, -1.4};
    std::array<double, 16> pose = Pose{}.Matrix();
    pose[0] = 1.5;
    scan::ScanResult out;
    EXPECT_THROW(
        p.Process(PointsView::Of(pt, 1), pose.data(), nullptr, nullptr, 0.0, &out, nullptr),
        std::invalid_argument);
    pose = Pose{}.Matrix();
    pose[7] = INFINITY;
    EXPECT_THROW(
        p.Process(PointsView::Of(pt, 1), pose.data(), nullptr, nullptr, 0.0, &out, nullptr),
        std::invalid_argument);
}

TEST(Pipeline, ARejectedFrameLeavesTheWorldPointsOfTheLastOne) {
    Pipeline p{Config()};
    const double first[] = {3.0, 0.0, -1.4, 4.0, 0.0, -1.4};
    const std::array<double, 16> pose = Pose::FromXyzRpy(1.0, 2.0, 0.0, 0, 0, 0.3).Matrix();
    scan::ScanResult out;
    p.Process(PointsView::Of(first, 2), pose.data(), nullptr, nullptr, 0.0, &out, nullptr);
    const std::vector<float> seen = p.WorldPoints();
    ASSERT_EQ(seen.size(), 6U);
    // One column id for three points: the analysis refuses the frame after the transform ran.
    const double second[] = {5.0, 0.0, -1.4, 6.0, 0.0, -1.4, 7.0, 0.0, -1.4};
    const std::int32_t column[] = {0};
    ColumnsView cols{column, 1, 1};
    EXPECT_THROW(
        p.Process(PointsView::Of(second, 3), pose.data(), &cols, nullptr, 0.1, &out, nullptr),
        std::invalid_argument);
    EXPECT_EQ(p.WorldPoints(), seen);
    // The next good frame's world points are its own.
    p.Process(PointsView::Of(second, 3), pose.data(), nullptr, nullptr, 0.2, &out, nullptr);
    ASSERT_EQ(p.WorldPoints().size(), 9U);
    const MountParams m = Config().mount;  // a translation alone
    const Vec3 w = Pose::FromMatrix(pose.data()).Apply({7.0 + m.x, m.y, -1.4 + m.z});
    EXPECT_NEAR(p.WorldPoints()[6], w.x, 1e-4);
    EXPECT_NEAR(p.WorldPoints()[7], w.y, 1e-4);
    EXPECT_NEAR(p.WorldPoints()[8], w.z, 1e-4);
}

TEST(Pipeline, RollAndPitchAreRemovedBeforeTheAnalysis) {
    // Flat ground seen by a vehicle pitched 10 degrees nose-up: still all ground.
    Scene2D scene = testing::FlatScene();
    const auto beams = scene.Cast(testing::kMountZ, -60.0, 10.0, 0.5);
    const double pitch = 10.0 * 3.14159265358979 / 180.0;
    // What a sensor on the pitched vehicle measures: the level beams turned by -pitch.
    std::vector<double> xyz;
    const Pose tilt = Pose::FromXyzRpy(0, 0, 0, 0, -pitch, 0);
    for (const Beam& b : beams) {
        const Vec3 q = tilt.Rotate({b.s, 0.0, b.z - testing::kMountZ});
        xyz.insert(xyz.end(), {q.x, q.y, q.z});
    }
    Config c;
    c.mount.x = 0.0;
    Pipeline p{c};
    const std::array<double, 16> pose = Pose::FromXyzRpy(0, 0, 0, 0, -pitch, 0.5).Matrix();
    scan::ScanResult out;
    std::vector<std::int32_t> zero(beams.size(), 0);
    ColumnsView cols{zero.data(), zero.size(), 1};
    p.Process(PointsView::Of(xyz.data(), beams.size()), pose.data(), &cols, nullptr, 0.0, &out,
              nullptr);
    int ground = 0;
    for (std::uint8_t l : out.label) ground += l == static_cast<std::uint8_t>(PointClass::kGround);
    EXPECT_GT(ground, static_cast<int>(beams.size()) - 8);
}

TEST(Pipeline, TheGroundReferenceLiesOnTheSlopeTheVehicleStandsOn) {
    // RAVON (default mount, 0.5 m ahead and 1.4 m up) pitched 25 degrees nose-up on a slope
    // as steep, heading 0.5 rad: gr_0 beneath the bumper lies on the slope's plane, 0.4 tan 25
    // above the origin but trusted within the ground band (0.1 m), and the slope ahead is
    // ground (on the level it would not be:
    // ScanAnalyzer.GroundReferenceLiesOnThePlaneTheVehicleStandsOn).
    const double pitch = 25.0 * 3.14159265358979 / 180.0;
    const Config c;
    const Pose tilt = Pose::FromXyzRpy(0, 0, 0, 0, -pitch, 0);
    const Pose aligned_T_sensor = tilt * Pose::FromXyzRpy(c.mount.x, 0, c.mount.z, 0, 0, 0);
    const double foot = aligned_T_sensor.t[0];
    const double height = aligned_T_sensor.t[2];
    EXPECT_NEAR(height, 0.5 * std::sin(pitch) + 1.4 * std::cos(pitch), 1e-9);
    Scene2D scene;  // s from the sensor foot, in the gravity-aligned frame
    scene.Terrain({{-3.0 - foot, -3.0 * std::tan(pitch)}, {40.0, (40.0 + foot) * std::tan(pitch)}});
    const auto beams = scene.Cast(height, -90.0, 90.0, 0.5);
    const Pose sensor_T_aligned = aligned_T_sensor.Inverse();
    std::vector<double> xyz;
    for (const Beam& b : beams) {
        const Vec3 q = sensor_T_aligned.Apply({b.s + foot, 0.0, b.z});
        xyz.insert(xyz.end(), {q.x, q.y, q.z});
    }
    Pipeline p{c};
    const std::array<double, 16> pose = Pose::FromXyzRpy(0, 0, 0, 0, -pitch, 0.5).Matrix();
    std::vector<std::int32_t> zero(beams.size(), 0);
    ColumnsView cols{zero.data(), zero.size(), 1};
    scan::ScanResult out;
    p.Process(PointsView::Of(xyz.data(), beams.size()), pose.data(), &cols, nullptr, 0.0, &out,
              nullptr);
    ASSERT_FALSE(out.ground.empty());
    EXPECT_NEAR(out.ground[0].z, std::min(0.4 * std::tan(pitch), 0.1), 1e-6);
    int ground = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
        const double x = beams[i].s + foot;
        if (x <= 0.41 || x >= 5.0) continue;
        EXPECT_EQ(out.label[i], static_cast<std::uint8_t>(PointClass::kGround)) << "x = " << x;
        ++ground;
    }
    EXPECT_GT(ground, 30);
}

TEST(Pipeline, ATrunkPassedByStaysInTheMapAndInTheSideSensor) {
    // The LMS291 looks ahead along +x; a trunk stands 6 m ahead, 2 m to the left.
    Config c;
    Pipeline p{c};
    Scene2D ahead = testing::FlatScene();
    const auto flat = SensorFrame(ahead.Cast(testing::kMountZ, -90.0, 90.0, 0.5));
    // First frame: the scan plane turned 18.4 degrees left passes through the trunk.
    Scene2D with_trunk = testing::FlatScene();
    const double dist = std::hypot(6.0, 2.0);
    with_trunk.Box(dist, dist + 0.4, 0.0, 6.0, 4);
    const auto beams = with_trunk.Cast(testing::kMountZ, -90.0, 90.0, 0.5);
    const double yaw = std::atan2(2.0, 6.0 - testing::kMountX);
    const std::array<double, 16> pan =
        Pose::FromXyzRpy(testing::kMountX, 0.0, testing::kMountZ, 0, 0, yaw).Matrix();
    std::vector<double> trunk_scan = SensorFrame(beams);
    std::vector<std::int32_t> zero(beams.size(), 0);
    ColumnsView cols{zero.data(), zero.size(), 1};
    scan::ScanResult out;
    std::array<double, 16> pose = Pose{}.Matrix();
    p.Process(PointsView::Of(trunk_scan.data(), beams.size()), pose.data(), &cols, pan.data(), 0.0,
              &out, nullptr);
    // Then drive 8 m forward, looking straight ahead over empty ground.
    std::vector<std::int32_t> zeros(flat.size() / 3, 0);
    ColumnsView flat_cols{zeros.data(), zeros.size(), 1};
    for (int k = 1; k <= 16; ++k) {
        pose = Pose::FromXyzRpy(0.5 * k, 0.0, 0.0, 0, 0, 0).Matrix();
        p.Process(PointsView::Of(flat.data(), flat.size() / 3), pose.data(), &flat_cols, nullptr,
                  0.1 * k, &out, nullptr);
    }
    // The trunk, at world x ~6.5, y ~2, is now beside the vehicle (at x = 8).
    bool in_map = false;
    for (double x = 6.0; x < 7.2; x += 0.1) {
        memory::Index idx;
        if (p.Map().IndexOf(x, 2.1, &idx) || p.Map().IndexOf(x, 1.9, &idx)) {
            in_map |= p.Map().Summary(idx).type == Obstacle::kInsurmountable;
        }
    }
    EXPECT_TRUE(in_map);
    float left = INFINITY;
    for (const auto& m : p.Sensors()) {
        if (m.name != "left/critical") continue;
        for (float d : m.distance) left = std::min(left, d);
    }
    EXPECT_LT(left, 1.6F);  // about 1.3 m from the vehicle's left side
}

}  // namespace
}  // namespace undergrowth
