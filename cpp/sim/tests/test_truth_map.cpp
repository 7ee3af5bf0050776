#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/truth_map.hpp"
#include "sim_fixtures.hpp"

namespace undergrowth::sim {
namespace {

using testing::kGrass;
using testing::kRock;
using testing::kWood;

std::uint8_t Code(Obstacle o) { return static_cast<std::uint8_t>(o); }

std::uint8_t ObstacleAt(const TruthRaster& r, double x, double y) {
    const int i = static_cast<int>(std::floor((x - r.x0) / r.resolution));
    const int j = static_cast<int>(std::floor((y - r.y0) / r.resolution));
    return r.obstacle[static_cast<std::size_t>(j) * r.nx + i];
}

World Forest() {
    Appearance canopy = testing::Permeable(kGrass, 1.0F, Obstacle::kVegetation);
    canopy.truth_high = Code(Obstacle::kHarmlessOverhang);
    canopy.split_height = 2.0F;
    Appearance branch = testing::Solid(kWood, Obstacle::kOverhanging);
    branch.truth_high = Code(Obstacle::kHarmlessOverhang);
    branch.split_height = 2.0F;
    return testing::MakeWorld(
        testing::FlatTerrain(),
        {MakeEllipsoid({3.0, 2.0, 0.1}, {0.4, 0.4, 0.3}, 0.0),      // rock
         MakeCylinder({-5.0, 0.0, -0.3}, {-5.0, 0.0, 8.0}, 0.25),   // trunk
         MakeEllipsoid({-5.0, 0.0, 6.0}, {3.0, 3.0, 2.0}, 0.0),     // high canopy
         MakeEllipsoid({8.0, -6.0, 1.0}, {1.0, 1.0, 1.2}, 0.0),     // low canopy / bush
         MakeCylinder({-10.0, 5.0, 1.2}, {-6.0, 5.0, 1.2}, 0.02),   // thin low branch
         MakeEllipsoid({0.0, -20.0, -2.0}, {1.0, 1.0, 1.0}, 0.0)},  // buried
        {testing::Solid(kRock, Obstacle::kTactile),
         testing::Solid(kWood, Obstacle::kInsurmountable), canopy, canopy, branch,
         testing::Solid(kRock, Obstacle::kTactile)});
}

TEST(TruthMap, KnownCells) {
    const World w = Forest();
    const TruthRaster r = RasterizeTruth(w, -25.0, -25.0, 0.2, 250, 250, 4);
    EXPECT_EQ(ObstacleAt(r, 3.05, 2.05), Code(Obstacle::kTactile));
    EXPECT_EQ(ObstacleAt(r, 3.05, 3.05), Code(Obstacle::kNone));
    EXPECT_EQ(ObstacleAt(r, -4.95, 0.05), Code(Obstacle::kInsurmountable));  // trunk wins
    EXPECT_EQ(ObstacleAt(r, -5.0, 2.0), Code(Obstacle::kHarmlessOverhang));
    EXPECT_EQ(ObstacleAt(r, 8.0, -6.0), Code(Obstacle::kVegetation));
    EXPECT_EQ(ObstacleAt(r, -8.0, 5.0), Code(Obstacle::kOverhanging));
    EXPECT_EQ(ObstacleAt(r, 0.0, -20.0), Code(Obstacle::kNone));
    EXPECT_EQ(ObstacleAt(r, 12.0, 12.0), Code(Obstacle::kNone));
}

TEST(TruthMap, GroundHeightVegetationAndSurface) {
    auto slope = [](double x, double y) { return 0.3 * x + 0.1 * y; };
    TerrainData d = testing::MakeTerrain(-10.0, -10.0, 0.1, 201, 201, slope);
    const std::size_t cx = 200;
    for (std::size_t j = 150; j < 200; ++j) {  // grass 0.4 m over y > 5 m
        for (std::size_t i = 0; i < cx; ++i) {
            d.veg_height[j * cx + i] = 0.4F;
            d.veg_density[j * cx + i] = 2.0F;
        }
    }
    d.truth[100 * cx + 100] = Code(Obstacle::kNegative);  // a hole at (0.05, 0.05)
    const World w = testing::MakeWorld(
        d, {MakeBox({-5.0, -5.0, slope(-5.0, -5.0) + 0.2}, {0.5, 0.5, 0.4}, 0.0)},
        {testing::Solid(kRock, Obstacle::kTactile)});
    const TruthRaster r = RasterizeTruth(w, -10.0, -10.0, 0.2, 100, 100, 2);
    for (int j = 0; j < r.ny; j += 7) {
        for (int i = 0; i < r.nx; i += 7) {
            const double x = -10.0 + (i + 0.5) * 0.2;
            const double y = -10.0 + (j + 0.5) * 0.2;
            EXPECT_NEAR(r.ground[j * r.nx + i], slope(x, y), 1e-5);
        }
    }
    EXPECT_EQ(ObstacleAt(r, 0.1, 0.1), Code(Obstacle::kNegative));
    EXPECT_EQ(ObstacleAt(r, 0.0, 8.0), Code(Obstacle::kVegetation));
    EXPECT_NEAR(r.vegetation[90 * r.nx + 50], 0.4F, 1e-6);
    EXPECT_EQ(r.vegetation[10 * r.nx + 50], 0.0F);
    const std::size_t rock = 25 * r.nx + 25;  // cell centred at (-4.9, -4.9)
    EXPECT_NEAR(r.surface[rock], slope(-5.0, -5.0) + 0.6, 1e-5);
    EXPECT_NEAR(r.surface[10 * r.nx + 80], r.ground[10 * r.nx + 80], 0.05);
}

TEST(TruthMap, SeverityPutsCriticalClassesFirst) {
    EXPECT_GT(Severity(Code(Obstacle::kInsurmountable)), Severity(Code(Obstacle::kVegetation)));
    EXPECT_GT(Severity(Code(Obstacle::kNegative)), Severity(Code(Obstacle::kTactile)));
    EXPECT_GT(Severity(Code(Obstacle::kVegetation)), Severity(Code(Obstacle::kHarmlessOverhang)));
    EXPECT_GT(Severity(Code(Obstacle::kHarmlessOverhang)), Severity(Code(Obstacle::kNone)));
}

}  // namespace
}  // namespace undergrowth::sim
