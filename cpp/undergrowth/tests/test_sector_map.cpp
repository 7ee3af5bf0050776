#include <gtest/gtest.h>

#include <cmath>

#include "map_helpers.hpp"
#include "undergrowth/sensors/sector_map.hpp"

namespace undergrowth::sensors {
namespace {

using testing::FrameBuilder;
constexpr double kPi = 3.14159265358979323846;

const SectorMap& Find(const std::vector<SectorMap>& maps, const std::string& name) {
    for (const auto& m : maps) {
        if (m.name == name) return m;
    }
    throw std::runtime_error("no map " + name);
}

std::vector<SectorMap> Fill(const memory::GridMap& map, const Pose& pose,
                            const std::vector<SectorRegion>& regions) {
    std::vector<SectorMap> out(2 * regions.size());
    for (std::size_t k = 0; k < regions.size(); ++k) {
        FillSectorMaps(map, pose, VehicleParams{}, regions[k], &out[2 * k], &out[2 * k + 1]);
    }
    return out;
}

TEST(SectorMap, FootprintDistance) {
    const VehicleParams v;  // x in [-2, 0.4], y in [-0.7, 0.7]
    EXPECT_DOUBLE_EQ(FootprintDistance(v, 0.0, 0.0), 0.0);
    EXPECT_DOUBLE_EQ(FootprintDistance(v, 3.4, 0.0), 3.0);
    EXPECT_DOUBLE_EQ(FootprintDistance(v, -1.0, -2.7), 2.0);
    EXPECT_NEAR(FootprintDistance(v, 3.4, 4.7), 5.0, 1e-12);
}

TEST(SectorMap, DefaultRegionsOfRavon) {
    const auto regions = DefaultRegions(Config());
    ASSERT_EQ(regions.size(), 5U);
    EXPECT_EQ(regions[0].name, "front");
    EXPECT_EQ(regions[0].Sectors(), 18);  // 180 degrees in 10 degree sectors
    EXPECT_EQ(regions[1].name, "lanes");
    EXPECT_EQ(regions[1].Sectors(), 7);
    EXPECT_EQ(regions[2].name, "left");
    EXPECT_EQ(regions[3].name, "right");
    EXPECT_EQ(regions[4].name, "rear");
}

TEST(SectorMap, PolarDistancesOnHandPlacedObstacles) {
    memory::GridMap map{Config()};
    map.Recentre(0.0, 0.0);
    FrameBuilder f;
    f.Object(5.45, 0.05, 1.0, Obstacle::kInsurmountable, 0)   // straight ahead, 5 m from bumper
        .Object(0.45, 3.05, 0.5, Obstacle::kTactile, 1)       // to the left, beside the bumper
        .Object(3.45, -3.05, 0.4, Obstacle::kVegetation, 2);  // 45 degrees to the right
    map.Insert(f.Frame());
    const auto maps = Fill(map, Pose{}, DefaultRegions(Config()));
    const SectorMap& all = Find(maps, "front");
    const SectorMap& critical = Find(maps, "front/critical");
    ASSERT_EQ(all.angle.size(), 18U);
    EXPECT_NEAR(all.angle[9], 0.5 * 10.0 * kPi / 180.0, 1e-6);
    // The trunk: the sector just left of straight ahead (bearing of its centre ~0.6 deg).
    EXPECT_NEAR(all.distance[9], 5.0 + 0.05, 0.11);
    EXPECT_EQ(all.type[9], static_cast<std::uint8_t>(Obstacle::kInsurmountable));
    EXPECT_EQ(critical.distance[9], all.distance[9]);
    // The rock at 90 degrees left, 2.3 m from the footprint's side.
    EXPECT_NEAR(all.distance[17], 3.1 - 0.7, 0.11);
    EXPECT_TRUE(std::isinf(critical.distance[17]));
    // The grass at -45 degrees: sector 4, not in the critical map.
    const int k = static_cast<int>((-kPi / 4 + kPi / 2) / (10.0 * kPi / 180.0));
    EXPECT_LT(all.distance[k], 5.0F);
    EXPECT_LT(all.rating[k], 0.5F);
    EXPECT_TRUE(std::isinf(critical.distance[k]));
}

TEST(SectorMap, CartesianLanesAndSides) {
    memory::GridMap map{Config()};
    map.Recentre(0.0, 0.0);
    FrameBuilder f;
    f.Object(4.45, 0.05, 1.0, Obstacle::kTactile, 0)            // middle lane
        .Object(2.45, 1.95, 1.0, Obstacle::kInsurmountable, 1)  // left outer lane (y in [1.5, 2.1))
        .Object(-1.0, 2.05, 1.0, Obstacle::kInsurmountable, 2)  // beside the vehicle, left
        .Object(-3.0, 0.05, 1.0, Obstacle::kNegative, 3);       // behind
    map.Insert(f.Frame());
    const auto maps = Fill(map, Pose{}, DefaultRegions(Config()));
    const SectorMap& lanes = Find(maps, "lanes");
    ASSERT_EQ(lanes.centre_y.size(), 7U);
    EXPECT_NEAR(lanes.distance[3], 4.1, 0.11);
    EXPECT_NEAR(lanes.distance[6], std::hypot(2.1, 1.3), 0.15);
    EXPECT_NEAR(lanes.centre_y[6], 1.8, 1e-6);
    EXPECT_TRUE(std::isinf(Find(maps, "lanes/critical").distance[3]));
    const SectorMap& left = Find(maps, "left/critical");
    float nearest = INFINITY;
    for (float d : left.distance) nearest = std::min(nearest, d);
    EXPECT_NEAR(nearest, 1.35, 0.11);
    float behind = INFINITY;
    for (float d : Find(maps, "rear/critical").distance) behind = std::min(behind, d);
    EXPECT_NEAR(behind, 0.9, 0.11);
}

TEST(SectorMap, RegionsTurnWithTheVehicle) {
    memory::GridMap map{Config()};
    map.Recentre(0.0, 0.0);
    FrameBuilder f;
    f.Object(0.05, 5.45, 1.0, Obstacle::kInsurmountable, 0);  // north of the vehicle
    map.Insert(f.Frame());
    const Pose facing_north = Pose::FromXyzRpy(0.0, 0.0, 0.0, 0.0, 0.0, kPi / 2);
    const auto maps = Fill(map, facing_north, DefaultRegions(Config()));
    const SectorMap& front = Find(maps, "front/critical");
    float nearest = INFINITY;
    for (float d : front.distance) nearest = std::min(nearest, d);
    EXPECT_NEAR(nearest, 5.0, 0.15);
    const auto east = Fill(map, Pose{}, DefaultRegions(Config()));
    for (float d : Find(east, "front/critical").distance) EXPECT_TRUE(std::isinf(d));
}

}  // namespace
}  // namespace undergrowth::sensors
