// Range-adaptive DBSCAN and the compatibility rules (paper Sec. V-D), and the rating.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "scene_helpers.hpp"
#include "undergrowth/scan/dbscan.hpp"

namespace undergrowth::testing {
namespace {

TEST(Clustering, TrunkUnderCanopyIsInsurmountable) {
    Scene2D scene = FlatScene();
    scene.Box(10.0, 10.5, 0.0, 8.0, 4);         // trunk at 10 m
    scene.Volume(7.0, 13.5, 3.0, 7.0, 1.5, 5);  // canopy from 3 m up
    for (const auto& beams : {Lms291Beams(), Hdl64Beams()}) {
        const Seen seen = Look(scene, beams);
        EXPECT_GE(seen.Share(4, Obstacle::kInsurmountable, 0.4, 1.9), 0.9);
        EXPECT_EQ(seen.CriticalOf(5), 0);
    }
}

// Grass up to a trunk's base chains to the trunk in DBSCAN; the tree rule then made every
// grass return of the chain INSURMOUNTABLE, a wall of false critical fields across a meadow
// under a tree. Only returns within cluster.trunk_reach of the trunk (its returns above half
// the robot's height) are the tree.
TEST(Clustering, GrassChainedToATrunksBaseIsNotTheTree) {
    Scene2D scene = FlatScene();
    scene.Volume(0.6, 3.1, 0.0, 0.6, 3.0, 2);  // dense 0.6 m grass up to the trunk
    scene.Box(3.0, 3.4, 0.0, 8.0, 4);          // trunk 2.5 m ahead of the sensor
    scene.Volume(0.0, 6.5, 3.0, 7.0, 1.5, 5);  // canopy from 3 m up, over the robot
    auto grass_critical = [](const Seen& seen) {
        int n = 0;
        for (std::size_t i = 0; i < seen.beams.size(); ++i) {
            n += seen.beams[i].tag == 2 && seen.beams[i].s < 2.5 && seen.result.critical[i] != 0;
        }
        return n;
    };
    Config chained;
    chained.cluster.trunk_reach = 100.0;  // the whole cluster is the tree, as before the rule
    int before = 0;
    int after = 0;
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
        const Seen seen = Look(scene, Lms291Beams(), seed);
        EXPECT_GE(seen.Share(4, Obstacle::kInsurmountable, 0.7, 1.9), 0.9) << "seed " << seed;
        after += grass_critical(seen);
        before += grass_critical(Look(scene, Lms291Beams(), seed, chained));
    }
    EXPECT_GT(before, 0);  // the scene does chain grass to the trunk
    EXPECT_EQ(after, 0);
}

// A dense bush just taller than the robot touches ground and SKY like a tree; the tree rule
// made it INSURMOUNTABLE, and the robot stalled beside bushes it could push through. The
// penetration evidence says it is flexible, its top is seen just over the robot's height and
// nothing lies above it: a bush (cluster.bush_above). A solid block of the same size stays
// insurmountable.
TEST(Clustering, ABushJustTallerThanTheRobotIsNotATree) {
    Scene2D bush = FlatScene();
    bush.Volume(6.0, 8.0, 0.0, 2.15, 2.5, 3);  // bush density, top 0.15 m over the robot
    Config as_tree;
    as_tree.cluster.bush_above = 0.0;  // every cluster touching ground and SKY is a tree
    double as_tree_share = 0.0;
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
        const Seen seen = Look(bush, Lms291Beams(), seed);
        EXPECT_EQ(seen.Share(3, Obstacle::kInsurmountable), 0.0) << "seed " << seed;
        EXPECT_EQ(seen.CriticalOf(3), 0) << "seed " << seed;
        as_tree_share +=
            Look(bush, Lms291Beams(), seed, as_tree).Share(3, Obstacle::kInsurmountable);
    }
    EXPECT_GT(as_tree_share, 0.0);  // the scene does reach the tree rule
    // Under a canopy, with leaves just above it, it may be a crown's low part: a tree.
    Scene2D under = bush;
    under.Volume(4.5, 11.0, 2.25, 6.0, 1.5, 5);
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
        const Seen seen = Look(under, Lms291Beams(), seed);
        EXPECT_GE(seen.Share(3, Obstacle::kInsurmountable), 0.5) << "seed " << seed;
    }
    Scene2D block = FlatScene();
    block.Box(6.0, 8.0, 0.0, 2.15, 3);
    for (const auto& beams : {Lms291Beams(), Hdl64Beams()}) {
        EXPECT_GE(Look(block, beams).Share(3, Obstacle::kInsurmountable, 0.4, 1.9), 0.9);
    }
}

// The bush rule judges single vertical scans only: in a ring scanner's frame of many columns
// (oblique walls show the same penetration there) the same bush stays a tree, in every column,
// exactly as with the rule off.
TEST(Clustering, TheBushRuleLeavesRingScannerFramesToTheTreeRule) {
    Scene2D bush = FlatScene();
    bush.Volume(6.0, 8.0, 0.0, 2.15, 2.5, 3);
    Config off;
    off.cluster.bush_above = 0.0;
    constexpr int kColumns = static_cast<int>(scan::ScanAnalyzer::kRingColumns) + 4;
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
        std::vector<Beam> beams;
        std::vector<double> xyz;
        std::vector<std::int32_t> column;
        std::mt19937 rng(seed);
        for (int c = 0; c < kColumns; ++c) {
            std::vector<Beam> one;
            for (double e : Lms291Beams()) {
                const auto hit = bush.Cast(kMountZ, e, e, 1.0, 40.0, rng());
                one.insert(one.end(), hit.begin(), hit.end());
            }
            const auto part = ToXyz(one, kMountX, 0.01 * c);
            xyz.insert(xyz.end(), part.begin(), part.end());
            beams.insert(beams.end(), one.begin(), one.end());
            column.insert(column.end(), one.size(), c);
        }
        const ColumnsView ids{column.data(), column.size(), 1};
        const PointsView points = PointsView::Of(xyz.data(), beams.size());
        const Vec3 sensor{kMountX, 0, kMountZ};
        scan::ScanAnalyzer with_rule{Config()};
        scan::ScanAnalyzer without{off};
        const scan::ScanResult ring = with_rule.AnalyzeCloud(points, sensor, &ids);
        const scan::ScanResult tree = without.AnalyzeCloud(points, sensor, &ids);
        int insurmountable = 0;
        for (std::size_t i = 0; i < beams.size(); ++i) {
            ASSERT_EQ(ring.obstacle[i], tree.obstacle[i]) << "seed " << seed << ", point " << i;
            insurmountable +=
                beams[i].tag == 3 &&
                ring.obstacle[i] == static_cast<std::uint8_t>(Obstacle::kInsurmountable);
        }
        EXPECT_GT(insurmountable, 0) << "seed " << seed;  // the tree rule does fire
        // one of those columns alone, a single vertical scan, is a bush
        const auto first = std::find(column.begin(), column.end(), 1) - column.begin();
        const scan::ScanResult single =
            scan::ScanAnalyzer{Config()}.AnalyzeScan(PointsView::Of(xyz.data(), first), sensor);
        for (std::size_t i = 0; i < static_cast<std::size_t>(first); ++i) {
            EXPECT_NE(single.obstacle[i], static_cast<std::uint8_t>(Obstacle::kInsurmountable));
        }
    }
}

TEST(Clustering, BranchAtBodyHeightOverhangsAndAboveTheRobotIsHarmless) {
    Scene2D low = FlatScene();
    low.Box(6.0, 6.12, 1.15, 0.12, 6);  // branch crossing at 1.2 m
    const Seen a = Look(low, Lms291Beams());
    EXPECT_EQ(a.Share(6, Obstacle::kOverhanging), 1.0);
    EXPECT_GT(a.CriticalOf(6), 0);
    Scene2D high = FlatScene();
    high.Box(6.0, 6.12, 2.95, 0.12, 6);  // at 3 m, over the 2 m robot
    const Seen b = Look(high, Lms291Beams());
    EXPECT_EQ(b.Share(6, Obstacle::kHarmlessOverhang), 1.0);
    EXPECT_EQ(b.CriticalOf(6), 0);
}

TEST(Clustering, SeventyFiveDegreeWallIsCritical) {
    Scene2D scene = FlatScene();
    const double t = std::tan(75.0 * 3.14159265358979 / 180.0);
    scene.Add(8.0, 0.0, 8.0 + 4.0 / t, 4.0, 7);
    const Seen seen = Look(scene, Lms291Beams());
    EXPECT_GE(seen.Share(7, Obstacle::kInsurmountable, 0.4, 1.9), 0.9);
}

TEST(Clustering, RatingFollowsTheBands) {
    Scene2D scene = FlatScene();
    scene.Box(5.0, 5.3, 0.0, 0.4, 1);           // rock: tactile
    scene.Volume(8.0, 12.0, 0.0, 0.4, 1.0, 2);  // grass: vegetation
    scene.Box(14.0, 14.4, 0.0, 6.0, 4);         // trunk: critical
    const Seen seen = Look(scene, Lms291Beams(), 3);
    const auto& r = seen.result;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const auto o = static_cast<Obstacle>(r.obstacle[i]);
        if (IsCritical(o)) EXPECT_EQ(r.rating[i], 1.0F);
        if (o == Obstacle::kTactile) EXPECT_GE(r.rating[i], 0.5F);
        if (o == Obstacle::kVegetation) EXPECT_LT(r.rating[i], 0.5F);
        if (o == Obstacle::kNone) EXPECT_LT(r.rating[i], 0.5F);
        EXPECT_EQ(r.critical[i] != 0, IsCritical(o));
    }
}

TEST(Clustering, OneObjectIsOneClusterAndGroundIsNone) {
    Scene2D scene = FlatScene();
    scene.Box(6.0, 6.5, 0.0, 0.7, 1);
    scene.Box(12.0, 12.4, 0.0, 5.0, 4);
    const Seen seen = Look(scene, Lms291Beams());
    std::set<std::int32_t> rock;
    std::set<std::int32_t> trunk;
    for (std::size_t i = 0; i < seen.beams.size(); ++i) {
        const std::int32_t c = seen.result.cluster[i];
        if (seen.beams[i].tag == 1 && seen.beams[i].z > 0.2) rock.insert(c);
        if (seen.beams[i].tag == 4 && seen.beams[i].z > 0.2) trunk.insert(c);
        if (seen.result.label[i] == static_cast<std::uint8_t>(PointClass::kGround) &&
            seen.result.obstacle[i] == 0) {
            EXPECT_EQ(c, -1);
        }
    }
    ASSERT_EQ(rock.size(), 1U);
    ASSERT_EQ(trunk.size(), 1U);
    EXPECT_GE(*rock.begin(), 0);
    EXPECT_NE(*rock.begin(), *trunk.begin());
}

TEST(Dbscan, RadiusGrowsWithRange) {
    scan::ColumnData col;
    col.sensor_z = 1.4F;
    col.beam_spacing = 0.0087F;
    col.p = {{2.0F, 1.0F}, {15.0F, 1.0F}};
    col.ResetPerPoint();
    const auto a = scan::AnalysisParams::From(Config());
    EXPECT_LT(scan::RadiusOf(col, 0, a).eps, scan::RadiusOf(col, 1, a).eps);
    EXPECT_NEAR(scan::RadiusOf(col, 1, a).eps, 0.2F + 0.02F * std::hypot(15.0F, 0.4F), 1e-4F);
}

TEST(Dbscan, LonePointIsNoiseAndPairsCluster) {
    scan::ColumnData col;
    col.sensor_z = 1.4F;
    col.beam_spacing = 0.0087F;
    col.p = {{3.0F, 0.5F}, {3.05F, 0.55F}, {6.0F, 0.5F}};
    col.ResetPerPoint();
    for (auto& c : col.cls) c = PointClass::kFarGround;
    const auto a = scan::AnalysisParams::From(Config());
    EXPECT_EQ(scan::RangeDbscan(&col, a), 1);
    EXPECT_EQ(col.cluster[0], col.cluster[1]);
    EXPECT_EQ(col.cluster[2], -1);
}

}  // namespace
}  // namespace undergrowth::testing

namespace undergrowth::testing {
namespace {

// The cell linking must give exactly the pairwise scan's clusters: the same ids for every
// point, over columns of walls, clumps, scattered returns and far sparse points.
TEST(Dbscan, CellLinkingEqualsThePairwiseScan) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0F, 1.0F);
    const auto a = scan::AnalysisParams::From(Config());
    for (int trial = 0; trial < 300; ++trial) {
        scan::ColumnData col;
        col.sensor_z = 1.0F + 1.5F * u(rng);
        col.beam_spacing = 0.002F + 0.02F * u(rng);
        std::vector<PlanePoint> p;
        const int parts = 1 + static_cast<int>(u(rng) * 6);
        for (int k = 0; k < parts; ++k) {
            const float s = 0.5F + 40.0F * u(rng);
            const float z = -0.5F + 3.0F * u(rng);
            const int count = 1 + static_cast<int>(u(rng) * 60);
            const int shape = static_cast<int>(u(rng) * 3);
            for (int j = 0; j < count; ++j) {
                if (shape == 0) {  // a wall: one s, rising z
                    p.push_back({s + 0.01F * u(rng), z + 0.05F * j});
                } else if (shape == 1) {  // a clump
                    p.push_back({s + 0.6F * u(rng), z + 0.6F * u(rng)});
                } else {  // scattered along the column
                    p.push_back({s + 8.0F * u(rng), z + 2.0F * u(rng)});
                }
            }
        }
        std::sort(p.begin(), p.end(), [](const PlanePoint& x, const PlanePoint& y) {
            return x.s != y.s ? x.s < y.s : x.z < y.z;
        });
        col.p = p;
        col.ResetPerPoint();
        for (auto& c : col.cls) c = u(rng) < 0.9F ? PointClass::kFarGround : PointClass::kGround;
        const int fast = scan::RangeDbscan(&col, a, scan::DbscanMethod::kAuto);
        const std::vector<std::int32_t> fast_id = col.cluster;
        const int slow = scan::RangeDbscan(&col, a, scan::DbscanMethod::kPairwise);
        ASSERT_EQ(fast, slow) << "trial " << trial;
        ASSERT_EQ(fast_id, col.cluster) << "trial " << trial;
        if (trial == 0) EXPECT_GT(fast, 0);
    }
}

// The order the points arrived in only speeds up the sort by elevation: radii and clusters
// are bit for bit those without it, whatever the order (beams top down, bottom up, shuffled)
// and with returns of equal elevation (which keep the s order).
TEST(Dbscan, ArrivalOrderGivesTheSameRadiiAndClusters) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0F, 1.0F);
    const auto a = scan::AnalysisParams::From(Config());
    for (int trial = 0; trial < 200; ++trial) {
        scan::ColumnData col;
        col.sensor_z = 1.0F + 1.5F * u(rng);
        std::vector<PlanePoint> p;
        const int beams = 8 + static_cast<int>(u(rng) * 56);
        float e = -0.4F;
        for (int k = 0; k < beams; ++k) {
            e += 0.003F + 0.01F * u(rng);
            const float s = 1.0F + 25.0F * u(rng);
            p.push_back({s, col.sensor_z + s * std::tan(e)});
            if (u(rng) < 0.2F) p.push_back(p.back());  // the same return twice
        }
        std::vector<PlanePoint> sorted = p;
        std::stable_sort(sorted.begin(), sorted.end(),
                         [](const PlanePoint& x, const PlanePoint& y) { return x.s < y.s; });
        col.p = sorted;
        col.ResetPerPoint();
        scan::EstimateBeamSpacing(&col, 0.01F);
        for (auto& c : col.cls) c = u(rng) < 0.8F ? PointClass::kFarGround : PointClass::kGround;
        const int want = scan::RangeDbscan(&col, a);
        const std::vector<std::int32_t> want_id = col.cluster;
        const std::vector<scan::Radius> want_radius = col.radius;
        std::vector<std::uint32_t> arrival(col.size());
        for (std::size_t k = 0; k < arrival.size(); ++k) arrival[k] = static_cast<std::uint32_t>(k);
        std::stable_sort(arrival.begin(), arrival.end(), [&col](std::uint32_t x, std::uint32_t y) {
            return col.elevation[x] > col.elevation[y];
        });
        const int order = trial % 3;  // 0 top down, 1 bottom up, 2 shuffled
        if (order == 1) std::reverse(arrival.begin(), arrival.end());
        if (order == 2) std::shuffle(arrival.begin(), arrival.end(), rng);
        col.arrival = arrival;
        ASSERT_EQ(scan::RangeDbscan(&col, a), want) << "trial " << trial;
        ASSERT_EQ(col.cluster, want_id) << "trial " << trial;
        for (std::size_t i = 0; i < col.size(); ++i) {
            if (!col.IsAbove(i)) continue;
            ASSERT_EQ(col.radius[i].eps, want_radius[i].eps) << "trial " << trial;
            ASSERT_EQ(col.radius[i].s, want_radius[i].s) << "trial " << trial;
        }
    }
}

}  // namespace
}  // namespace undergrowth::testing
