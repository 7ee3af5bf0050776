#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
    f.Object(5.45, 0.05, 1.0, Obstacle::kInsurmountable, 0)     // straight ahead, 5 m from bumper
        .Object(5.45, 0.05, 1.5, Obstacle::kInsurmountable, 0)  // (a trunk gives many returns)
        .Object(0.45, 3.05, 0.5, Obstacle::kTactile, 1)         // to the left, beside the bumper
        .Object(3.45, -3.05, 0.4, Obstacle::kVegetation, 2);    // 45 degrees to the right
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
        .Object(2.45, 1.95, 1.5, Obstacle::kInsurmountable, 1)
        .Object(-1.0, 2.05, 1.0, Obstacle::kInsurmountable, 2)  // beside the vehicle, left
        .Object(-1.0, 2.05, 1.5, Obstacle::kInsurmountable, 2)
        .Object(-3.0, 0.05, 1.0, Obstacle::kNegative, 3)  // behind
        .Object(-3.0, 0.05, 0.9, Obstacle::kNegative, 3);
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
    f.Object(0.05, 5.45, 1.0, Obstacle::kInsurmountable, 0)  // north of the vehicle
        .Object(0.05, 5.45, 1.5, Obstacle::kInsurmountable, 0);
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

// The reference the clipped scan must equal: every field of the map, tested on its own.
void BruteFill(const memory::GridMap& map, const Pose& pose, const SectorRegion& region,
               SectorMap* all, SectorMap* critical) {
    const auto n = static_cast<std::size_t>(region.Sectors());
    for (SectorMap* m : {all, critical}) {
        m->distance.assign(n, INFINITY);
        m->rating.assign(n, 0.0F);
        m->type.assign(n, 0);
        m->count.assign(n, 0);
    }
    const double yaw = pose.Yaw();
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (int r = 0; r < map.Size(); ++r) {
        for (int col = 0; col < map.Size(); ++col) {
            const memory::Index idx{r, col};
            if (!map.At(idx).Known()) continue;
            const memory::FieldSummary f = map.Summary(idx);
            if (f.type == Obstacle::kNone || f.type == Obstacle::kHarmlessOverhang) continue;
            const Vec3 w = map.CentreOf(idx);
            const double vx = c * (w.x - pose.t[0]) + s * (w.y - pose.t[1]);
            const double vy = -s * (w.x - pose.t[0]) + c * (w.y - pose.t[1]);
            const int k = SectorOf(region, vx, vy);
            if (k < 0) continue;
            const auto d = static_cast<float>(FootprintDistance(VehicleParams{}, vx, vy));
            for (SectorMap* m : {all, critical}) {
                if (m == critical && !IsCritical(f.type)) continue;
                const auto i = static_cast<std::size_t>(k);
                ++m->count[i];
                if (d < m->distance[i] || (d == m->distance[i] && f.rating > m->rating[i])) {
                    m->distance[i] = d;
                    m->rating[i] = f.rating;
                    m->type[i] = static_cast<std::uint8_t>(f.type);
                }
            }
        }
    }
}

// Whatever the heading, the fields the sector maps visit (only those the region's box, turned
// into the world, can hold) give exactly what testing every field of the map gives.
TEST(SectorMap, VisitingTheRegionsFieldsOnlyEqualsTestingEveryField) {
    memory::GridMap map{Config()};
    map.Recentre(0.0, 0.0);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Obstacle types[] = {Obstacle::kVegetation,     Obstacle::kTactile,
                              Obstacle::kInsurmountable, Obstacle::kOverhanging,
                              Obstacle::kNegative,       Obstacle::kStep};
    FrameBuilder f;
    for (int k = 0; k < 1500; ++k) {
        f.Object(15.0 * u(rng), 15.0 * u(rng), 0.8 + 0.6 * u(rng), types[k % 6], k);
        f.Ground(15.0 * u(rng), 15.0 * u(rng));  // fields of ground alone hold no obstacle
    }
    map.Insert(f.Frame());
    std::vector<SectorRegion> regions = DefaultRegions(Config());
    SectorRegion round = regions[0];  // a full circle about an offset apex
    round.name = "round";
    round.origin_x = -1.0;
    round.origin_y = 0.5;
    round.fov = 2.0 * kPi;
    round.sector_width = 2.0 * kPi / 36.0;
    round.range = 7.0;
    regions.push_back(round);
    SectorRegion back = regions[0];  // 270 degrees looking back-left
    back.name = "back";
    back.heading = 2.5;
    back.fov = 1.5 * kPi;
    back.sector_width = back.fov / 27.0;
    regions.push_back(back);
    SectorRegion turned = back;  // the same, its heading given two turns further
    turned.name = "turned";
    turned.heading = back.heading + 4.0 * kPi;
    regions.push_back(turned);
    int compared = 0;
    for (int trial = 0; trial < 24; ++trial) {
        const double yaw = trial < 8 ? trial * 0.25 * kPi : kPi * u(rng);  // axes, diagonals
        const Pose pose = Pose::FromXyzRpy(2.0 * u(rng), 2.0 * u(rng), 0.0, 0.0, 0.0, yaw);
        for (const SectorRegion& region : regions) {
            SectorMap all, critical, want_all, want_critical;
            FillSectorMaps(map, pose, VehicleParams{}, region, &all, &critical);
            BruteFill(map, pose, region, &want_all, &want_critical);
            EXPECT_EQ(all.count, want_all.count) << region.name << ", trial " << trial;
            EXPECT_EQ(all.distance, want_all.distance) << region.name << ", trial " << trial;
            EXPECT_EQ(all.rating, want_all.rating) << region.name << ", trial " << trial;
            EXPECT_EQ(all.type, want_all.type) << region.name << ", trial " << trial;
            EXPECT_EQ(critical.count, want_critical.count) << region.name << ", trial " << trial;
            EXPECT_EQ(critical.distance, want_critical.distance) << region.name;
            for (int n : want_all.count) compared += n;
        }
    }
    EXPECT_GT(compared, 10000);  // the regions held many obstacle fields
}

}  // namespace
}  // namespace undergrowth::sensors
