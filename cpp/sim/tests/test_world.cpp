#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/random.hpp"
#include "sim/world.hpp"
#include "sim_fixtures.hpp"

namespace undergrowth::sim {
namespace {

using testing::kGrass;
using testing::kRock;
using testing::kWater;
using testing::kWood;
using testing::MakeWorld;

constexpr auto kVeg = static_cast<std::uint8_t>(Obstacle::kVegetation);

// A permeable slab 4 m thick across x in [5, 9], beams along +x at 1 m over flat ground.
World SlabWorld(float density, int copies = 1) {
    std::vector<Primitive> shapes;
    std::vector<Appearance> looks;
    for (int k = 0; k < copies; ++k) {
        shapes.push_back(MakeBox({7.0, 0.0, 1.0}, {2.0, 10.0, 0.9}, 0.0));
        looks.push_back(testing::Permeable(kGrass, density, Obstacle::kVegetation));
    }
    return MakeWorld(testing::FlatTerrain(), shapes, looks);
}

// Share of n beams that stop in the slab within each depth [m].
std::vector<double> StopShares(const World& w, const std::vector<double>& depths, int n) {
    std::vector<double> share(depths.size(), 0.0);
    const Ray ray{{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}};
    for (int k = 0; k < n; ++k) {
        const Hit hit = w.Cast(ray, 30.0, RayKey(42, k));
        if (hit.source < 0) continue;
        for (std::size_t d = 0; d < depths.size(); ++d) {
            if (hit.t - 5.0 <= depths[d]) share[d] += 1.0 / n;
        }
    }
    return share;
}

TEST(World, PermeableSlabMatchesBeerLambert) {
    const float density = 0.5F;
    const std::vector<double> depths = {0.5, 1.0, 2.0, 4.0};
    const int n = 10000;
    const auto share = StopShares(SlabWorld(density), depths, n);
    for (std::size_t d = 0; d < depths.size(); ++d) {
        const double expected = 1.0 - std::exp(-density * depths[d]);
        EXPECT_NEAR(share[d], expected, testing::ThreeSigma(expected, n)) << depths[d] << " m";
    }
}

TEST(World, OverlappingVolumesAddTheirDensities) {
    const std::vector<double> depths = {1.0};
    const int n = 10000;
    const auto share = StopShares(SlabWorld(0.3F, 2), depths, n);
    const double expected = 1.0 - std::exp(-0.6);
    EXPECT_NEAR(share[0], expected, testing::ThreeSigma(expected, n));
}

TEST(World, SameKeySameReturnOtherKeysDiffer) {
    const World w = SlabWorld(0.5F);
    const Ray ray{{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}};
    int differ = 0;
    for (int k = 0; k < 100; ++k) {
        const Hit a = w.Cast(ray, 30.0, RayKey(1, k));
        const Hit b = w.Cast(ray, 30.0, RayKey(1, k));
        EXPECT_EQ(a.t, b.t);
        EXPECT_EQ(a.source, b.source);
        if (w.Cast(ray, 30.0, RayKey(2, k)).t != a.t) ++differ;
    }
    EXPECT_GT(differ, 90);
}

TEST(World, NearestSolidWinsAndCarriesItsTruth) {
    const World w = MakeWorld(testing::FlatTerrain(),
                              {MakeEllipsoid({6.0, 0.0, 0.2}, {0.5, 0.5, 0.4}, 0.0),
                               MakeCylinder({9.0, 0.0, -0.5}, {9.0, 0.0, 10.0}, 0.3)},
                              {testing::Solid(kRock, Obstacle::kTactile),
                               testing::Solid(kWood, Obstacle::kInsurmountable)});
    const Hit rock = w.Cast({{0.0, 0.0, 0.3}, {1.0, 0.0, 0.0}}, 50.0, 1);
    EXPECT_EQ(rock.source, 0);
    EXPECT_EQ(rock.material, kRock);
    EXPECT_EQ(rock.truth, static_cast<std::uint8_t>(Obstacle::kTactile));
    EXPECT_NEAR(rock.t, 6.0 - 0.5 * std::sqrt(1.0 - 0.0625), 1e-9);
    const Hit trunk = w.Cast({{0.0, 0.0, 1.5}, {1.0, 0.0, 0.0}}, 50.0, 1);
    EXPECT_EQ(trunk.source, 1);
    EXPECT_NEAR(trunk.t, 8.7, 1e-9);
    EXPECT_EQ(trunk.truth, static_cast<std::uint8_t>(Obstacle::kInsurmountable));
    const Hit ground = w.Cast({{0.0, 3.0, 1.5}, Normalized({1.0, 0.0, -0.5})}, 50.0, 1);
    EXPECT_EQ(ground.source, kGround);
    EXPECT_NEAR(ground.t, std::sqrt(1.25) * 3.0, 1e-6);
    EXPECT_FALSE(std::isfinite(w.Cast({{0.0, 0.0, 1.5}, {1.0, 0.0, 0.0}}, 8.0, 1).t));
}

TEST(World, BranchTruthSplitsAtTheRobotHeight) {
    Appearance branch = testing::Solid(kWood, Obstacle::kOverhanging);
    branch.truth_high = static_cast<std::uint8_t>(Obstacle::kHarmlessOverhang);
    branch.split_height = 2.0F;
    const World w = MakeWorld(testing::FlatTerrain(),
                              {MakeCylinder({5.0, -3.0, 1.0}, {5.0, 3.0, 3.0}, 0.05)}, {branch});
    const Hit low = w.Cast({{0.0, -1.5, 1.5}, {1.0, 0.0, 0.0}}, 20.0, 1);
    const Hit high = w.Cast({{0.0, 1.5, 2.5}, {1.0, 0.0, 0.0}}, 20.0, 1);
    EXPECT_EQ(low.truth, static_cast<std::uint8_t>(Obstacle::kOverhanging));
    EXPECT_EQ(high.truth, static_cast<std::uint8_t>(Obstacle::kHarmlessOverhang));
}

TEST(World, GrassLayerReturnsAreVegetation) {
    const World w = MakeWorld(testing::WithGrass(testing::FlatTerrain(), 0.6F, 5.0F));
    const Hit hit = w.Cast({{0.0, 0.0, 1.5}, Normalized({1.0, 0.0, -0.3})}, 50.0, 3);
    EXPECT_EQ(hit.source, kVegetationLayer);
    EXPECT_EQ(hit.truth, kVeg);
    EXPECT_EQ(hit.material, kGrass);
}

TEST(World, WaterReturnsOnlySomeBeams) {
    const World w = MakeWorld(testing::FlatTerrain(), {MakeDisk({5.0, 0.0, 0.05}, 3.0, 3.0, 0.0)},
                              {testing::Solid(kWater, Obstacle::kNone)});
    const Ray ray{{0.0, 0.0, 1.5}, Normalized({5.0, 0.0, -1.45})};
    const int n = 10000;
    int returns = 0;
    for (int k = 0; k < n; ++k) {
        const Hit hit = w.Cast(ray, 50.0, RayKey(9, k));
        if (hit.source == 0) ++returns;
        EXPECT_NE(hit.source, kGround);  // a lost beam is lost, not passed to the bottom
    }
    EXPECT_NEAR(static_cast<double>(returns) / n, 0.3, testing::ThreeSigma(0.3, n));
}

TEST(World, RejectsUnknownMaterials) {
    EXPECT_THROW(MakeWorld(testing::FlatTerrain(), {MakeBox({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 0.0)},
                           {testing::Solid(9, Obstacle::kTactile)}),
                 std::invalid_argument);
}

}  // namespace
}  // namespace undergrowth::sim
