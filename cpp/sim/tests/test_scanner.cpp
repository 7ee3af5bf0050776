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
    // The 7 beams below the horizon (-1 to -15 deg) meet the ground within 100 m; above, none.
    ASSERT_EQ(out.size(), static_cast<std::size_t>(7 * s.columns));
    for (std::size_t i = 0; i < out.size(); ++i) {
        EXPECT_NEAR(out.xyz[3 * i + 2], -1.5F, 1e-4F);
        const double e = s.elevation[out.ring[i]];
        EXPECT_NEAR(out.range[i], 1.5 / std::sin(-e), 1e-3 * out.range[i]);
        EXPECT_EQ(out.source[i], kGround);
        EXPECT_EQ(out.truth[i], 0);
        EXPECT_GE(out.ring[i], 9);
    }
    EXPECT_NEAR(out.time.back(), 0.1 * (s.columns - 1) / s.columns, 1e-12);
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
