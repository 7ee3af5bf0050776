// Refinements of the load-bearing surface (paper Sec. V-C and the trap in Eq. 1).
#include <gtest/gtest.h>

#include "scene_helpers.hpp"

namespace undergrowth::testing {
namespace {

TEST(Surface, FlatTopOfAWideRockIsNotGround) {
    // Eq. 1 alone climbs onto a 1.2 m long top 0.55 m up; the shadow behind it gives it away.
    Scene2D scene = FlatScene();
    scene.Box(6.0, 7.2, 0.0, 0.55, 1);
    const Seen seen = Look(scene, Lms291Beams());
    for (std::size_t i = 0; i < seen.beams.size(); ++i) {
        if (seen.beams[i].tag == 1 && seen.beams[i].z > 0.5) {
            EXPECT_NE(seen.result.label[i], static_cast<std::uint8_t>(PointClass::kGround));
            EXPECT_EQ(seen.result.obstacle[i], static_cast<std::uint8_t>(Obstacle::kTactile));
        }
    }
    for (const PlanePoint& g : seen.result.ground) EXPECT_LT(g.z, 0.1F) << g.s;
}

TEST(Surface, LongRaisedPlatformStaysSurfaceWithAStepInFront) {
    Scene2D scene;  // 0.5 m up for 6 m: a terrace, longer than the ledge length
    scene.Terrain({{-3.0, 0.0}, {6.0, 0.0}, {6.0, 0.5}, {12.0, 0.5}, {12.0, 0.0}, {60.0, 0.0}});
    const Seen seen = Look(scene, Lms291Beams());
    bool raised = false;
    for (const PlanePoint& g : seen.result.ground) raised |= g.z > 0.45F && g.s > 7.0F;
    EXPECT_TRUE(raised);
    int step = 0;
    for (std::size_t i = 0; i < seen.beams.size(); ++i) {
        step += seen.result.obstacle[i] == static_cast<std::uint8_t>(Obstacle::kStep);
    }
    EXPECT_GT(step, 0);
}

TEST(Surface, PenetratingReturnUnderGrassTopsBecomesGround) {
    // Hand-made: grass tops at 0.4 m around a return on the ground that Eq. 1's greedy choice
    // would leave beneath the surface.
    std::vector<Beam> beams;
    for (int k = 0; k < 30; ++k) beams.push_back({1.0 + 0.1 * k, 0.0, 0});
    beams.push_back({4.3, 0.42, 2});
    beams.push_back({4.5, 0.40, 2});
    beams.push_back({4.6, 0.0, 0});  // the penetrating return
    beams.push_back({4.8, 0.41, 2});
    for (int k = 0; k < 30; ++k) beams.push_back({5.2 + 0.1 * k, 0.0, 0});
    scan::ScanAnalyzer analyzer{Config()};
    const auto xyz = ToXyz(beams, kMountX);
    const auto r =
        analyzer.AnalyzeScan(PointsView::Of(xyz.data(), beams.size()), {kMountX, 0, kMountZ});
    EXPECT_EQ(r.label[32], static_cast<std::uint8_t>(PointClass::kGround));
    for (std::size_t i = 0; i < beams.size(); ++i) {
        if (beams[i].tag == 2)
            EXPECT_NE(r.label[i], static_cast<std::uint8_t>(PointClass::kGround));
        EXPECT_EQ(r.critical[i], 0);
    }
}

}  // namespace
}  // namespace undergrowth::testing
