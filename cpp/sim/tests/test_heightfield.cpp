#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/heightfield.hpp"
#include "sim_fixtures.hpp"

namespace undergrowth::sim {
namespace {

using testing::MakeTerrain;

double Plane(double x, double y) { return 0.2 * x - 0.1 * y + 1.0; }

TEST(Heightfield, PlaneIsExactBetweenNodes) {
    const Heightfield hf(MakeTerrain(-20.0, -20.0, 0.25, 161, 161, Plane));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-19.0, 19.0);
    for (int k = 0; k < 200; ++k) {
        const double x = u(rng);
        const double y = u(rng);
        EXPECT_NEAR(hf.Height(x, y), Plane(x, y), 1e-5);
    }
    EXPECT_TRUE(std::isnan(hf.Height(21.0, 0.0)));
    EXPECT_EQ(hf.CellAt(-21.0, 0.0), -1);
}

TEST(Heightfield, RaysHitThePlaneAnalytically) {
    const Heightfield hf(MakeTerrain(-20.0, -20.0, 0.25, 161, 161, Plane));
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(-15.0, 15.0);
    for (int k = 0; k < 500; ++k) {
        const double x = u(rng);
        const double y = u(rng);
        const Vec3 o{x, y, Plane(x, y) + 4.0 + 0.2 * u(rng)};
        const Vec3 target{u(rng), u(rng), 0.0};
        const Vec3 on_plane{target.x, target.y, Plane(target.x, target.y)};
        const Ray ray{o, Normalized(on_plane - o)};
        // Plane: n . p = c with n = (0.2, -0.1, -1), c = -1.
        const Vec3 n{0.2, -0.1, -1.0};
        const double t_exact = (-1.0 - Dot(n, o)) / Dot(n, ray.dir);
        const TerrainHit hit = hf.March(ray, 0.0, 100.0, kInf);
        ASSERT_TRUE(std::isfinite(hit.t));
        EXPECT_FALSE(hit.vegetation);
        EXPECT_NEAR(hit.t, t_exact, 1e-4);
    }
}

TEST(Heightfield, BumpyTerrainFirstCrossingIsFound) {
    std::mt19937 rng(7);
    std::normal_distribution<double> bump(0.0, 0.3);
    TerrainData d = MakeTerrain(0.0, 0.0, 0.2, 101, 101, [](double, double) { return 0.0; });
    for (float& h : d.height) h = static_cast<float>(bump(rng));
    const Heightfield hf(d);
    std::uniform_real_distribution<double> u(0.5, 19.5);
    std::uniform_real_distribution<double> el(-0.4, -0.02);
    for (int k = 0; k < 300; ++k) {
        const double az = 6.283 * u(rng) / 20.0;
        const double e = el(rng);
        const Ray ray{{u(rng), u(rng), 1.5},
                      {std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e)}};
        const TerrainHit hit = hf.March(ray, 0.0, 100.0, kInf);
        if (!std::isfinite(hit.t)) continue;  // left the terrain
        const Vec3 p = ray.At(hit.t);
        EXPECT_NEAR(p.z, hf.Height(p.x, p.y), 1e-4);
        for (double t = 0.0; t < hit.t - 1e-3; t += 0.01) {  // above the ground before
            const Vec3 q = ray.At(t);
            ASSERT_GT(q.z, hf.Height(q.x, q.y) - 1e-6) << "missed an earlier crossing";
        }
    }
}

TEST(Heightfield, GrazingAndVerticalRaysAndLeavingTheTerrain) {
    const Heightfield hf(testing::FlatTerrain());
    const double e = -2.0 * kPi / 180.0;
    const TerrainHit graze =
        hf.March({{0.0, 0.0, 1.0}, {std::cos(e), 0.0, std::sin(e)}}, 0.0, 100.0, kInf);
    EXPECT_NEAR(graze.t, 1.0 / std::sin(-e), 1e-6);
    EXPECT_NEAR(hf.March({{3.3, -7.1, 2.0}, {0.0, 0.0, -1.0}}, 0.0, 10.0, kInf).t, 2.0, 1e-9);
    EXPECT_FALSE(std::isfinite(hf.March({{0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}}, 0.0, 500.0, kInf).t));
    EXPECT_FALSE(std::isfinite(hf.March({{0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}}, 0.0, 500.0, kInf).t));
    // The graze lands 28.6 m out: nothing within 20 m.
    EXPECT_FALSE(std::isfinite(
        hf.March({{0.0, 0.0, 1.0}, {std::cos(e), 0.0, std::sin(e)}}, 0.0, 20.0, kInf).t));
}

TEST(Heightfield, GrassLayerStopsBeamsWithBeerLambert) {
    const float h = 0.5F;
    const float density = 1.6F;
    const Heightfield hf(testing::WithGrass(testing::FlatTerrain(), h, density));
    // Beams 45 deg down cross sqrt(2) h of grass; the budget is the Exp(1) optical depth.
    const double s = std::sqrt(0.5);
    const Ray ray{{0.0, 0.0, 2.0}, {s, 0.0, -s}};
    const double path = h / s;
    std::mt19937 rng(8);
    std::exponential_distribution<double> budget(1.0);
    const int n = 10000;
    int stopped = 0;
    for (int k = 0; k < n; ++k) {
        const TerrainHit hit = hf.March(ray, 0.0, 10.0, budget(rng));
        ASSERT_TRUE(std::isfinite(hit.t));
        if (hit.vegetation) {
            ++stopped;
            EXPECT_LE(ray.At(hit.t).z, h + 1e-6);
            EXPECT_GE(ray.At(hit.t).z, -1e-6);
        } else {
            EXPECT_NEAR(hit.t, 2.0 / s, 1e-6);
        }
    }
    const double expected = 1.0 - std::exp(-density * path);
    EXPECT_NEAR(static_cast<double>(stopped) / n, expected, testing::ThreeSigma(expected, n));
}

TEST(Heightfield, RejectsBadRasters) {
    TerrainData d = testing::FlatTerrain();
    d.truth.pop_back();
    EXPECT_THROW(Heightfield{d}, std::invalid_argument);
    TerrainData e = testing::FlatTerrain();
    e.height[7] = std::nanf("");
    EXPECT_THROW(Heightfield{e}, std::invalid_argument);
}

}  // namespace
}  // namespace undergrowth::sim
