#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "undergrowth/scan/ground.hpp"

namespace undergrowth::scan {
namespace {

std::vector<PlanePoint> Line(double s0, double s1, double step, double slope, double z0 = 0.0) {
    std::vector<PlanePoint> pts;
    for (double s = s0; s <= s1 + 1e-9; s += step) {
        pts.push_back({static_cast<float>(s), static_cast<float>(z0 + slope * (s - s0))});
    }
    return pts;
}

std::vector<std::int32_t> Reps(const std::vector<PlanePoint>& pts, double d_min = 0.2,
                               double climb_deg = 45.0) {
    std::vector<std::int32_t> reps;
    RepresentativeSearch search{d_min, std::tan(climb_deg * 3.14159265358979 / 180.0)};
    ExtractRepresentatives(pts.data(), pts.size(), {0.0F, 0.0F}, search, &reps);
    return reps;
}

TEST(Ground, FlatGroundIsFollowedToTheEnd) {
    const auto pts = Line(0.05, 10.0, 0.05, 0.0);
    const auto reps = Reps(pts);
    ASSERT_FALSE(reps.empty());
    EXPECT_EQ(reps.back(), static_cast<std::int32_t>(pts.size()) - 1);
    // Uniform distribution: consecutive representatives about d_min apart, never farther.
    for (std::size_t i = 1; i < reps.size(); ++i) {
        EXPECT_LE(pts[reps[i]].s - pts[reps[i - 1]].s, 0.2F + 1e-5F);
    }
}

TEST(Ground, RepresentativesAreStrictlyIncreasingInS) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> s(0.0F, 15.0F);
    std::uniform_real_distribution<float> z(-0.5F, 1.5F);
    std::vector<PlanePoint> pts(500);
    for (auto& p : pts) p = {s(rng), z(rng)};
    std::sort(pts.begin(), pts.end(), [](auto a, auto b) { return a.s < b.s; });
    const auto reps = Reps(pts);
    float prev_s = 0.0F;
    float prev_z = 0.0F;
    for (std::int32_t r : reps) {
        EXPECT_GT(pts[r].s, prev_s);
        EXPECT_LT(std::abs(pts[r].z - prev_z), pts[r].s - prev_s);  // within 45 degrees
        prev_s = pts[r].s;
        prev_z = pts[r].z;
    }
}

TEST(Ground, TwentyDegreeRampIsClimbed) {
    auto pts = Line(0.05, 3.0, 0.05, 0.0);
    const auto ramp = Line(3.05, 8.0, 0.05, std::tan(20.0 * 3.14159265 / 180.0), 0.0);
    pts.insert(pts.end(), ramp.begin(), ramp.end());
    const auto reps = Reps(pts);
    EXPECT_NEAR(pts[reps.back()].s, 8.0F, 1e-4F);
    EXPECT_NEAR(pts[reps.back()].z, 4.95 * std::tan(20.0 * 3.14159265 / 180.0), 1e-3);
}

TEST(Ground, SeventyDegreeWallIsNotGround) {
    auto pts = Line(0.05, 3.0, 0.05, 0.0);
    const auto wall = Line(3.02, 3.6, 0.02, std::tan(70.0 * 3.14159265 / 180.0), 0.0);
    pts.insert(pts.end(), wall.begin(), wall.end());
    const auto reps = Reps(pts);
    for (std::int32_t r : reps) EXPECT_LE(pts[r].z, 0.06F);
    EXPECT_LE(pts[reps.back()].s, 3.05F);
}

TEST(Ground, LowestPointBeneathVegetationWins) {
    // Above every ground point at s = 0.1 k a higher grass return: the ground is found.
    std::vector<PlanePoint> pts;
    for (int k = 1; k <= 60; ++k) {
        const float s = 0.1F * k;
        pts.push_back({s, 0.0F});
        pts.push_back({s + 0.01F, 0.3F});
    }
    const auto reps = Reps(pts);
    for (std::int32_t r : reps) EXPECT_EQ(pts[r].z, 0.0F);
    EXPECT_GT(pts[reps.back()].s, 5.9F);
}

TEST(Ground, EmptyWindowSearchContinuesToTheNextPointInTheCone) {
    // Ground to 2 m, a shadow, ground again from 5 m (a gap beyond d_min).
    auto pts = Line(0.1, 2.0, 0.1, 0.0);
    const auto far = Line(5.0, 6.0, 0.1, 0.0);
    pts.insert(pts.end(), far.begin(), far.end());
    const auto reps = Reps(pts);
    EXPECT_NEAR(pts[reps.back()].s, 6.0F, 1e-4F);
}

TEST(Ground, ACanopyBehindItsTrunksShadowIsNotGround) {
    // Flat ground to 9.7 m, a trunk (9.75 m, 0..2.5 m: outside the cone), its shadow, and the
    // underside of a canopy rising from 2.4 m at 10.5 m to 3.2 m at 13 m: inside the 45 degree
    // cone from the last ground point, yet 2.4 m up across a 0.8 m gap.
    auto pts = Line(0.05, 9.7, 0.05, 0.0);
    for (double z = 0.0; z <= 2.5; z += 0.1) pts.push_back({9.75F, static_cast<float>(z)});
    const auto canopy = Line(10.5, 13.0, 0.1, 0.32, 2.4);
    pts.insert(pts.end(), canopy.begin(), canopy.end());
    const auto reps = Reps(pts);
    ASSERT_FALSE(reps.empty());
    for (std::int32_t r : reps) EXPECT_LE(pts[r].z, 0.06F) << pts[r].s;
    EXPECT_LE(pts[reps.back()].s, 9.75F);
}

TEST(Ground, AFarCanopyBeyondALongShadowIsNotGround) {
    // As a panned LMS291 saw it in a random course: the last ground return at 9.6 m, nothing
    // (a shadow) to 18.7 m, then a canopy's underside 3.6-5.5 m up, a 21 degree rise.
    auto pts = Line(0.1, 9.6, 0.3, 0.0);
    for (double s = 18.75; s <= 20.0; s += 0.05) {
        pts.push_back({static_cast<float>(s), static_cast<float>(3.6 + 1.5 * (s - 18.75))});
    }
    const auto reps = Reps(pts);
    ASSERT_FALSE(reps.empty());
    EXPECT_LE(pts[reps.back()].s, 9.65F);
}

TEST(Ground, AHillBeyondARocksShadowIsStillClimbed) {
    // Ground to 4 m, a rock's shadow to 5.5 m, then a 20 degree hill: its first return lies
    // 0.55 m above the last ground point, within max_step + 1.5 m x tan(15 deg).
    auto pts = Line(0.05, 4.0, 0.05, 0.0);
    const double t25 = std::tan(20.0 * 3.14159265 / 180.0);
    const auto hill = Line(5.5, 9.0, 0.1, t25, 1.5 * t25);
    pts.insert(pts.end(), hill.begin(), hill.end());
    const auto reps = Reps(pts);
    EXPECT_NEAR(pts[reps.back()].s, 9.0F, 1e-3F);
}

// The case of random course 1007 (a panned LMS291 0.8 m up, looking down into a hollow): the
// search stepped across a bush's shadow onto the lowest leaves of a canopy, 0.8 m above the
// sensor, while the beam to the ground 19 m out passed 2.3 m beneath them.
TEST(Ground, RepresentativesABeamPassedBeneathAreDropped) {
    const float sensor_z = 0.8F;
    std::vector<PlanePoint> pts = Line(0.5, 3.0, 0.25, -0.03, -0.6);  // ground, falling
    const auto first_canopy = static_cast<std::int32_t>(pts.size());
    pts.push_back({12.5F, 1.6F});  // the canopy's lowest leaves
    pts.push_back({13.4F, 1.55F});
    pts.push_back({19.4F, -1.5F});  // ground beyond, seen beneath them
    std::vector<std::int32_t> reps;
    for (std::int32_t k = 0; k < static_cast<std::int32_t>(pts.size()); ++k) reps.push_back(k);
    DropFloatingRepresentatives(pts.data(), pts.size(), sensor_z, 0.5F, &reps);
    EXPECT_EQ(std::count(reps.begin(), reps.end(), first_canopy), 0);
    EXPECT_EQ(std::count(reps.begin(), reps.end(), first_canopy + 1), 0);
    EXPECT_EQ(reps.size(), pts.size() - 2);  // the ground, near and far, stays
    EXPECT_EQ(reps.back(), static_cast<std::int32_t>(pts.size()) - 1);
}

// Whatever is seen beyond real ground is seen over it: a rock's flat top, a ledge's edge and a
// hill beyond a shadow keep their representatives; so do grass tops within the margin that a
// beam penetrated.
TEST(Ground, GroundSeenOverIsNeverDropped) {
    const float sensor_z = 1.4F;
    // Level ground, a 0.6 m rock's flat top, the ground seen again where the lines of sight
    // over the rock's edge come down (8.4 m), a ledge 0.5 m down seen beyond its edge, a hill.
    std::vector<PlanePoint> pts = Line(0.5, 4.0, 0.1, 0.0);
    const auto rock = Line(4.2, 4.8, 0.1, 0.0, 0.6);
    pts.insert(pts.end(), rock.begin(), rock.end());
    const auto behind = Line(8.5, 10.0, 0.1, 0.0);
    pts.insert(pts.end(), behind.begin(), behind.end());
    const auto low = Line(13.7, 16.0, 0.2, 0.0, -0.5);
    pts.insert(pts.end(), low.begin(), low.end());
    const auto hill = Line(17.0, 19.0, 0.2, 0.3, -0.5);
    pts.insert(pts.end(), hill.begin(), hill.end());
    std::vector<std::int32_t> reps;
    for (std::int32_t k = 0; k < static_cast<std::int32_t>(pts.size()); ++k) reps.push_back(k);
    const std::size_t all = reps.size();
    DropFloatingRepresentatives(pts.data(), pts.size(), sensor_z, 0.5F, &reps);
    EXPECT_EQ(reps.size(), all);
    // Grass tops 0.4 m up over ground that a beam reached 1 m farther: within the margin.
    std::vector<PlanePoint> grass = {{3.0F, 0.4F}, {3.2F, 0.4F}, {4.2F, 0.0F}};
    std::vector<std::int32_t> grass_reps = {0, 1, 2};
    DropFloatingRepresentatives(grass.data(), grass.size(), sensor_z, 0.5F, &grass_reps);
    EXPECT_EQ(grass_reps.size(), 3U);
    // The same tops 1 m up float beyond the margin.
    grass = {{3.0F, 1.0F}, {3.2F, 1.0F}, {4.2F, 0.0F}};
    grass_reps = {0, 1, 2};
    DropFloatingRepresentatives(grass.data(), grass.size(), sensor_z, 0.5F, &grass_reps);
    EXPECT_EQ(grass_reps, std::vector<std::int32_t>{2});
}

TEST(Ground, NothingInTheConeGivesNoRepresentative) {
    const std::vector<PlanePoint> pts = {{0.1F, 1.0F}, {0.2F, 2.0F}};
    EXPECT_TRUE(Reps(pts).empty());
    EXPECT_TRUE(Reps({}).empty());
}

TEST(Ground, ClassesFollowTheBands) {
    const ClassBands b;  // 0.1, 0.3, 2.0
    EXPECT_EQ(ClassOfHeight(0.0F, b), PointClass::kGround);
    EXPECT_EQ(ClassOfHeight(-0.1F, b), PointClass::kGround);
    EXPECT_EQ(ClassOfHeight(-0.11F, b), PointClass::kBeneathGround);
    EXPECT_EQ(ClassOfHeight(0.2F, b), PointClass::kNearGround);
    EXPECT_EQ(ClassOfHeight(1.0F, b), PointClass::kFarGround);
    EXPECT_EQ(ClassOfHeight(2.5F, b), PointClass::kSky);
}

TEST(GroundProfile, InterpolatesAndExtrapolatesOnlyNearItsEnds) {
    GroundProfile g;
    g.Reset({-0.1F, 0.0F});
    g.Append({1.0F, 0.0F}, 0);
    g.Append({2.0F, 1.0F}, 1);
    EXPECT_FLOAT_EQ(g.HeightAt(1.5F, 1.0F), 0.5F);
    EXPECT_FLOAT_EQ(g.HeightAt(2.0F, 1.0F), 1.0F);
    EXPECT_FLOAT_EQ(g.HeightAt(2.5F, 1.0F), 1.5F);  // continues the last segment
    EXPECT_TRUE(std::isnan(g.HeightAt(3.5F, 1.0F)));
    EXPECT_FLOAT_EQ(g.HeightAt(-0.6F, 1.0F), 0.0F);  // level with gr_0 behind it
    EXPECT_TRUE(std::isnan(g.HeightAt(-1.2F, 1.0F)));
}

TEST(GroundProfile, InsertKeepsOrderAndRemembersThePoint) {
    GroundProfile g;
    g.Reset({0.0F, 0.0F});
    g.Append({2.0F, 0.0F}, 5);
    EXPECT_TRUE(g.Insert({1.0F, -0.5F}, 3));
    EXPECT_FALSE(g.Insert({1.0F, -0.7F}, 4));
    ASSERT_EQ(g.size(), 3U);
    EXPECT_EQ(g.NodePoints()[1], 3);
    EXPECT_FLOAT_EQ(g.HeightAt(1.5F, 1.0F), -0.25F);
    EXPECT_EQ(g.SegmentAt(1.5F), 1U);
    EXPECT_EQ(g.SegmentAt(-0.5F), 0U);
    EXPECT_EQ(g.SegmentAt(9.0F), 1U);
    EXPECT_FLOAT_EQ(g.SlopeAt(0.5F), -0.5F);
    g.Erase(1, 2);
    EXPECT_EQ(g.size(), 2U);
    EXPECT_FLOAT_EQ(g.HeightAt(1.5F, 1.0F), 0.0F);
}

TEST(GroundProfile, SingleNodeIsLevel) {
    GroundProfile g;
    g.Reset({0.0F, 0.2F});
    EXPECT_FLOAT_EQ(g.HeightAt(0.5F, 1.0F), 0.2F);
    EXPECT_TRUE(std::isnan(g.HeightAt(1.5F, 1.0F)));
}

}  // namespace
}  // namespace undergrowth::scan
