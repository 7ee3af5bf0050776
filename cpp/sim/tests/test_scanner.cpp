#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/scanner.hpp"
#include "sim_fixtures.hpp"

namespace undergrowth::sim {
namespace {

Rigid At(double x, double y, double z) {
    Rigid p;
    p.t = {x, y, z};
    return p;
}

SensorModel Noiseless(SensorModel s) {
    s.range_noise = 0.0;
    s.dropout = 0.0;
    return s;
}

TEST(Scanner, FlatGroundSeenByAVlp16) {
    const World w = testing::MakeWorld(testing::FlatTerrain());
    const SensorModel s = Noiseless(Vlp16());
    ScanPoints out;
    CastScan(w, s, At(1.0, 2.0, 1.5), 0.0, 7, 0, &out);
    // The 8 beams below the horizon (-1 to -15 deg) meet the ground; above, none. The -1 deg
    // beam meets it 86 m out, beyond the terrain's 50 m: the ground goes on level with the edge.
    ASSERT_EQ(out.size(), static_cast<std::size_t>(8 * s.columns));
    for (std::size_t i = 0; i < out.size(); ++i) {
        EXPECT_NEAR(out.xyz[3 * i + 2], -1.5F, 1e-4F);
        const double e = s.elevation[out.ring[i]];
        EXPECT_NEAR(out.range[i], 1.5 / std::sin(-e), 1e-3 * out.range[i]);
        EXPECT_EQ(out.source[i], kGround);
        EXPECT_EQ(out.truth[i], 0);
        EXPECT_GE(out.ring[i], 8);
    }
    EXPECT_NEAR(out.time.back(), 0.1 * (s.columns - 1) / s.columns, 1e-12);
}

TEST(Scanner, BeyondTheEdgeTheGroundGoesOnLevelWithIt) {
    // Terrain rising 0.1 m per metre in x over [-50, 50]: at its edge x = 50 it stands 5 m up.
    const World w = testing::MakeWorld(testing::MakeTerrain(
        -50.0, -50.0, 0.5, 201, 201, [](double x, double) { return 0.1 * x; }));
    Ray ray;
    ray.origin = {40.0, 0.0, 6.0};
    const double e = -2.0 * 3.14159265358979 / 180.0;  // 2 deg down, along +x
    ray.dir = {std::cos(e), 0.0, std::sin(e)};
    const Hit hit = w.Cast(ray, 200.0, 1);
    // The ray passes the edge at 1 - 10 tan 2deg = 0.65 m over it and meets the plane z = 5 m.
    ASSERT_EQ(hit.source, kGround);
    EXPECT_NEAR(ray.At(hit.t).z, 5.0, 0.03);  // the edge height, half a node inside it
    EXPECT_GT(ray.At(hit.t).x, 50.0);
    EXPECT_EQ(hit.truth, 0);
    ray.dir = {std::cos(e), 0.0, -std::sin(e)};  // rising: nothing
    EXPECT_EQ(w.Cast(ray, 200.0, 1).source, kNoReturn);
}

TEST(Scanner, SameKeyIsBitIdenticalOtherKeyIsNot) {
    const World w = testing::MakeWorld(testing::WithGrass(testing::FlatTerrain(), 0.5F, 2.0F));
    const SensorModel s = Vlp16();
    ScanPoints a, b, c;
    CastScan(w, s, At(0.0, 0.0, 1.5), 0.0, 11, 0, &a);
    CastScan(w, s, At(0.0, 0.0, 1.5), 0.0, 11, 0, &b);
    CastScan(w, s, At(0.0, 0.0, 1.5), 0.0, 12, 0, &c);
    EXPECT_EQ(a.xyz, b.xyz);
    EXPECT_EQ(a.source, b.source);
    EXPECT_NE(a.xyz, c.xyz);
}

TEST(Scanner, DropoutAndNoiseStatistics) {
    const World w = testing::MakeWorld(testing::FlatTerrain());
    SensorModel s = Noiseless(Os1(64));
    s.dropout = 0.2;
    s.range_noise = 0.05;
    s.max_range = 40.0;  // within the 50 m terrain in every direction
    ScanPoints out;
    CastScan(w, s, At(0.0, 0.0, 2.0), 0.0, 5, 0, &out);
    int down = 0;  // beams meeting the ground within the maximum range
    for (double e : s.elevation) down += 2.0 / std::sin(-e) <= s.max_range && e < 0.0;
    const int n = down * s.columns;
    const double kept = static_cast<double>(out.size()) / n;
    EXPECT_NEAR(kept, 0.8, testing::ThreeSigma(0.8, n));
    double sum = 0.0, sum2 = 0.0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double err = out.range[i] - 2.0 / std::sin(-s.elevation[out.ring[i]]);
        sum += err;
        sum2 += err * err;
    }
    const double mean = sum / out.size();
    EXPECT_NEAR(mean, 0.0, 3.0 * 0.05 / std::sqrt(out.size()));
    EXPECT_NEAR(std::sqrt(sum2 / out.size() - mean * mean), 0.05, 0.002);
}

TEST(Scanner, RangeLimitsCutReturns) {
    const World w = testing::MakeWorld(testing::FlatTerrain());
    SensorModel s = Noiseless(Vlp16());
    s.min_range = 6.0;
    s.max_range = 20.0;
    ScanPoints out;
    CastScan(w, s, At(0.0, 0.0, 1.5), 0.0, 1, 0, &out);
    ASSERT_GT(out.size(), 0u);
    for (float r : out.range) {
        EXPECT_GE(r, 6.0F);
        EXPECT_LE(r, 20.0F);
    }
}

TEST(Scanner, PannedLineScannerLooksAlongItsPan) {
    const World w = testing::MakeWorld(testing::FlatTerrain());
    const SensorModel s = Noiseless(Lms291Pan());
    ScanPoints out;
    CastScan(w, s, At(0.0, 0.0, 1.4), 0.25, 3, 4, &out);  // pan +65 deg
    ASSERT_GT(out.size(), 100u);
    for (std::size_t i = 0; i < out.size(); ++i) {
        const float x = out.xyz[3 * i];
        const float y = out.xyz[3 * i + 1];
        EXPECT_EQ(out.column[i], 4);
        EXPECT_NEAR(out.pan[i], 65.0 * kPi / 180.0, 1e-6);
        if (std::hypot(x, y) > 0.1F) EXPECT_NEAR(std::atan2(y, x), 65.0 * kPi / 180.0, 1e-5);
    }
}

}  // namespace
}  // namespace undergrowth::sim
