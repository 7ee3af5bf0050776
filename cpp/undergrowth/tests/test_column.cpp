#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "undergrowth/core/fast_math.hpp"
#include "undergrowth/scan/column.hpp"
#include "undergrowth/scan/column_data.hpp"

namespace undergrowth::scan {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(Column, GroundReferenceOfRavonFrontScannerIsBehindTheSensorAtTheBumper) {
    const VehicleParams v;
    // LMS291 at x = 0.5, looking ahead: the line y = 0 last leaves the footprint at x = 0.4.
    EXPECT_NEAR(GroundReferenceS(0.5, 0.0, 1.0, 0.0, v), -0.1, 1e-12);
}

TEST(Column, GroundReferenceOfPannedScannerFollowsThePanAngle) {
    const VehicleParams v;
    const double a = 65.0 * kDeg;
    // The line leaves through the front edge x = 0.4 while |y| <= 0.7 holds.
    EXPECT_NEAR(GroundReferenceS(0.5, 0.0, std::cos(a), std::sin(a), v), -0.1 / std::cos(a), 1e-12);
}

TEST(Column, LineMissingTheFootprintTakesTheFarthestCorner) {
    const VehicleParams v;
    // Sideways from x = 0.5: the line x = 0.5 never crosses the footprint (x <= 0.4).
    EXPECT_NEAR(GroundReferenceS(0.5, 0.0, 0.0, 1.0, v), 0.7, 1e-12);
}

TEST(Column, RoofSensorColumnsLeaveThroughTheNearestEdge) {
    const VehicleParams v;  // footprint x in [-2, 0.4], y in [-0.7, 0.7]
    EXPECT_NEAR(GroundReferenceS(-0.8, 0.0, 1.0, 0.0, v), 1.2, 1e-12);   // forward
    EXPECT_NEAR(GroundReferenceS(-0.8, 0.0, -1.0, 0.0, v), 1.2, 1e-12);  // backward
    EXPECT_NEAR(GroundReferenceS(-0.8, 0.0, 0.0, 1.0, v), 0.7, 1e-12);   // left
}

TEST(Column, PrincipalDirectionPointsToTheBulkOfThePoints) {
    const double dx[] = {1.0, 2.0, 3.0, -0.1};
    const double dy[] = {1.0, 2.0, 3.0, -0.1};
    double ux = 0.0;
    double uy = 0.0;
    ASSERT_TRUE(PrincipalDirection(dx, dy, 4, &ux, &uy));
    EXPECT_NEAR(ux, std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(uy, std::sqrt(0.5), 1e-9);
}

TEST(Column, PrincipalDirectionOfNothingIsUndefined) {
    const double zero[] = {0.0, 0.0};
    double ux = 7.0;
    double uy = 7.0;
    EXPECT_FALSE(PrincipalDirection(zero, zero, 2, &ux, &uy));
    EXPECT_EQ(ux, 7.0);
    EXPECT_FALSE(PrincipalDirection(zero, zero, 0, &ux, &uy));
}

TEST(Column, FrameProjectsOntoTheDirection) {
    const VehicleParams v;
    const ColumnFrame f = MakeColumnFrame(0.5, 0.0, 1.4, 0.0, 2.0, v);
    EXPECT_NEAR(f.dir_y, 1.0, 1e-12);
    EXPECT_NEAR(f.S(0.5, 3.0), 3.0, 1e-12);
    EXPECT_NEAR(f.S(9.0, 3.0), 3.0, 1e-12);  // lateral offset is ignored
}

// SpacingAt's table look-up must return what the binary search over the beams returns, for
// every elevation: on a beam, between beams, at the midpoints, outside the fan.
TEST(ColumnData, SpacingTableEqualsTheSearch) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0F, 1.0F);
    for (int trial = 0; trial < 100; ++trial) {
        ColumnData col;
        col.sensor_z = 1.7F;
        const int beams = 4 + static_cast<int>(u(rng) * 120);
        float e = -0.5F + 0.2F * u(rng);
        for (int k = 0; k < beams; ++k) {
            // Uneven fans: dense bands, sparse gaps, the HDL-64's two spacings.
            e += (u(rng) < 0.2F ? 0.02F : 0.002F) * (0.5F + u(rng));
            const float s = 5.0F + 20.0F * u(rng);
            col.p.push_back({s, col.sensor_z + s * std::tan(e)});
        }
        col.ResetPerPoint();
        EstimateBeamSpacing(&col, 0.01F);
        col.IndexBeams();
        ASSERT_FALSE(col.beam_lut.empty());
        std::vector<float> queries = {-10.0F, 10.0F};
        for (std::size_t k = 0; k < col.beam_elevation.size(); ++k) {
            queries.push_back(col.beam_elevation[k]);
            if (k > 0)
                queries.push_back(0.5F * (col.beam_elevation[k - 1] + col.beam_elevation[k]));
        }
        for (int q = 0; q < 200; ++q) queries.push_back(-0.6F + 0.9F * u(rng));
        std::vector<float> fast;
        for (float q : queries) fast.push_back(col.SpacingAt(q));
        col.beam_lut_for = 0;                           // the search alone,
        col.spacing_queries = ColumnData::kIndexAfter;  // building no table on the way
        for (std::size_t q = 0; q < queries.size(); ++q) {
            ASSERT_EQ(fast[q], col.SpacingAt(queries[q]))
                << "trial " << trial << " e " << queries[q];
        }
    }
}

// The beam spacing from the elevations in arrival order (descending, as a ring scanner
// delivers a column top down, ascending, a few firings out of place, or shuffled beyond the
// insertion sort's budget) equals the spacing from the s-ordered column, table and all.
TEST(ColumnData, BeamSpacingFromArrivalOrderEqualsTheGeneralSort) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0F, 1.0F);
    for (int trial = 0; trial < 60; ++trial) {
        ColumnData ref;
        ref.sensor_z = 1.7F;
        const int beams = 4 + static_cast<int>(u(rng) * 120);
        float e = -0.45F;
        std::vector<PlanePoint> arrival;  // top down, two firings of some beams
        for (int k = 0; k < beams; ++k) {
            e += (u(rng) < 0.2F ? 0.02F : 0.003F) * (0.5F + u(rng));
            const float s = 3.0F + 30.0F * u(rng);
            arrival.push_back({s, ref.sensor_z + s * std::tan(e)});
            if (u(rng) < 0.3F) arrival.push_back({s * 1.01F, ref.sensor_z + s * std::tan(e)});
        }
        std::reverse(arrival.begin(), arrival.end());
        const int order = trial % 4;  // 0 descending, 1 ascending, 2 a few swaps, 3 shuffled
        if (order == 1) std::reverse(arrival.begin(), arrival.end());
        if (order == 2) {
            for (std::size_t k = 1; k < arrival.size(); k += 7)
                std::swap(arrival[k - 1], arrival[k]);
        }
        if (order == 3) std::shuffle(arrival.begin(), arrival.end(), rng);
        std::vector<PlanePoint> by_s = arrival;
        std::stable_sort(by_s.begin(), by_s.end(),
                         [](const PlanePoint& a, const PlanePoint& b) { return a.s < b.s; });
        ref.p = by_s;
        ref.ResetPerPoint();
        const float want = EstimateBeamSpacing(&ref, 0.01F);
        ColumnData col;
        col.sensor_z = ref.sensor_z;
        col.p = by_s;
        col.ResetPerPoint();
        std::vector<float> elev;
        for (const PlanePoint& q : arrival) {
            elev.push_back(FastAtan2(q.z - col.sensor_z, q.s));  // ResetPerPoint's arithmetic
        }
        const float got = EstimateBeamSpacing(&col, 0.01F, elev.data());
        ASSERT_EQ(got, want) << "trial " << trial << " order " << order;
        ASSERT_EQ(col.beam_elevation, ref.beam_elevation) << "trial " << trial;
        ASSERT_EQ(col.beam_gap, ref.beam_gap) << "trial " << trial;
        ASSERT_EQ(col.beam_lut, ref.beam_lut) << "trial " << trial;
    }
}

// The caller that hands over the elevations' maximum gets the column the one-argument reset
// computes itself.
TEST(ColumnData, ResetWithTheTopGivenEqualsTheComputedTop) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0F, 1.0F);
    for (int n : {0, 1, 2, 17, 300}) {
        ColumnData ref;
        ref.sensor_z = 1.7F;
        for (int k = 0; k < n; ++k) ref.p.push_back({1.0F + 40.0F * u(rng), 4.0F * u(rng) - 1.0F});
        ref.ResetPerPoint();
        ColumnData col;
        col.sensor_z = ref.sensor_z;
        col.p = ref.p;
        float top = -std::numeric_limits<float>::infinity();
        for (float e : ref.elevation) top = std::max(top, e);
        col.ResetPerPoint(ref.elevation.data(), top);
        ASSERT_EQ(col.elevation, ref.elevation) << n;
        ASSERT_EQ(col.top_elevation, ref.top_elevation) << n;
        ASSERT_EQ(col.size(), ref.size()) << n;
        ASSERT_EQ(col.cluster, ref.cluster) << n;
    }
}

// ListGround keeps its list until the classes are reset, then lists the new GROUND points.
TEST(ColumnData, GroundListFollowsTheReset) {
    ColumnData col;
    col.sensor_z = 1.7F;
    for (int k = 0; k < 6; ++k) col.p.push_back({1.0F + static_cast<float>(k), 0.0F});
    col.ResetPerPoint();
    EXPECT_TRUE(col.ListGround().empty());
    col.ResetPerPoint();
    col.cls[1] = col.cls[4] = PointClass::kGround;
    EXPECT_EQ(col.ListGround(), (std::vector<std::uint32_t>{1, 4}));
    EXPECT_EQ(col.ListGround(), (std::vector<std::uint32_t>{1, 4}));
    col.ResetPerPoint();
    col.cls[0] = PointClass::kGround;
    EXPECT_EQ(col.ListGround(), (std::vector<std::uint32_t>{0}));
}

}  // namespace
}  // namespace undergrowth::scan
