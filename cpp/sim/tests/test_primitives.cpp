#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim/primitives.hpp"

namespace undergrowth::sim {
namespace {

Ray RayTo(Vec3 origin, Vec3 target) { return {origin, Normalized(target - origin)}; }

TEST(Primitives, PlaneHitIsWhereTheLineCrossesIt) {
    const Primitive plane = MakeDisk({0.0, 0.0, 1.0}, kInf, kInf, 0.0);
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    for (int k = 0; k < 100; ++k) {
        const Vec3 o{u(rng), u(rng), 3.0};
        const Ray ray = RayTo(o, {u(rng), u(rng), 0.0});
        const Interval in = Intersect(plane, ray);
        ASSERT_FALSE(in.Empty());
        EXPECT_NEAR(in.enter, 2.0 / -ray.dir.z, 1e-9);
        EXPECT_NEAR(ray.At(in.enter).z, 1.0, 1e-12);
    }
    EXPECT_TRUE(Intersect(plane, {{0.0, 0.0, 3.0}, {1.0, 0.0, 0.0}}).Empty());  // parallel
}

TEST(Primitives, DiskIsAnEllipseTurnedByYaw) {
    // Radii 2 along its own x, 0.5 along its own y; turned 90 deg, so 2 m along world y.
    const Primitive disk = MakeDisk({1.0, 1.0, 0.0}, 2.0, 0.5, 0.5 * kPi);
    const Vec3 down{0.0, 0.0, -1.0};
    EXPECT_FALSE(Intersect(disk, {{1.0, 2.9, 5.0}, down}).Empty());
    EXPECT_TRUE(Intersect(disk, {{1.0, 3.1, 5.0}, down}).Empty());
    EXPECT_FALSE(Intersect(disk, {{1.4, 1.0, 5.0}, down}).Empty());
    EXPECT_TRUE(Intersect(disk, {{1.6, 1.0, 5.0}, down}).Empty());
}

TEST(Primitives, BoxSlabsGiveEntryAndExit) {
    const Primitive box = MakeBox({0.0, 0.0, 0.5}, {1.0, 2.0, 0.5}, 0.0);
    const Interval in = Intersect(box, {{-5.0, 0.0, 0.5}, {1.0, 0.0, 0.0}});
    EXPECT_NEAR(in.enter, 4.0, 1e-12);
    EXPECT_NEAR(in.exit, 6.0, 1e-12);
    EXPECT_TRUE(Intersect(box, {{-5.0, 0.0, 1.1}, {1.0, 0.0, 0.0}}).Empty());
    // A unit square turned 45 deg shows its corner, sqrt(2) from the centre.
    const Primitive turned = MakeBox({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 0.25 * kPi);
    const Interval c = Intersect(turned, {{-5.0, 0.0, 0.0}, {1.0, 0.0, 0.0}});
    EXPECT_NEAR(c.enter, 5.0 - std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(c.exit, 5.0 + std::sqrt(2.0), 1e-12);
}

TEST(Primitives, EllipsoidRadiiAlongItsAxes) {
    const Primitive e = MakeEllipsoid({0.0, 0.0, 0.0}, {2.0, 1.0, 0.5}, 0.0);
    const Interval x = Intersect(e, {{-5.0, 0.0, 0.0}, {1.0, 0.0, 0.0}});
    EXPECT_NEAR(x.enter, 3.0, 1e-12);
    EXPECT_NEAR(x.exit, 7.0, 1e-12);
    EXPECT_NEAR(Intersect(e, {{0.0, 0.0, 10.0}, {0.0, 0.0, -1.0}}).enter, 9.5, 1e-12);
    const Primitive turned = MakeEllipsoid({0.0, 0.0, 0.0}, {2.0, 1.0, 0.5}, 0.5 * kPi);
    EXPECT_NEAR(Intersect(turned, {{-5.0, 0.0, 0.0}, {1.0, 0.0, 0.0}}).enter, 4.0, 1e-12);
    // Random rays at the centre: the entry point lies on the surface.
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 200; ++k) {
        const Ray ray = RayTo({8.0 * u(rng), 8.0 * u(rng), 8.0}, {u(rng), 0.5 * u(rng), 0.0});
        const Interval in = Intersect(e, ray);
        ASSERT_FALSE(in.Empty());
        const Vec3 p = ray.At(in.enter);
        EXPECT_NEAR(p.x * p.x / 4.0 + p.y * p.y + p.z * p.z / 0.25, 1.0, 1e-9);
    }
}

TEST(Primitives, VerticalCylinderSideAndCap) {
    const Primitive trunk = MakeCylinder({0.0, 0.0, 0.0}, {0.0, 0.0, 5.0}, 0.3);
    const Interval side = Intersect(trunk, {{-5.0, 0.0, 1.0}, {1.0, 0.0, 0.0}});
    EXPECT_NEAR(side.enter, 4.7, 1e-12);
    EXPECT_NEAR(side.exit, 5.3, 1e-12);
    EXPECT_TRUE(Intersect(trunk, {{-5.0, 0.0, 5.1}, {1.0, 0.0, 0.0}}).Empty());
    EXPECT_TRUE(Intersect(trunk, {{-5.0, 0.31, 1.0}, {1.0, 0.0, 0.0}}).Empty());
    EXPECT_NEAR(Intersect(trunk, {{0.1, 0.0, 10.0}, {0.0, 0.0, -1.0}}).enter, 5.0, 1e-12);
}

TEST(Primitives, TiltedCylinderHitsLieOnItsSurface) {
    const Vec3 p0{0.0, -2.0, 1.0};
    const Vec3 p1{0.5, 2.0, 1.4};
    const Primitive branch = MakeCylinder(p0, p1, 0.1);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int k = 0; k < 200; ++k) {
        const double f = u(rng);
        const Vec3 on_axis = p0 + f * (p1 - p0);
        const Ray ray = RayTo({-6.0, 10.0 * (u(rng) - 0.5), 0.5 + 2.0 * u(rng)}, on_axis);
        const Interval in = Intersect(branch, ray);
        ASSERT_FALSE(in.Empty());
        const Vec3 q = ray.At(in.enter) - p0;
        const double along = Dot(q, branch.axis);
        const double off_axis = Norm(q - along * branch.axis);
        EXPECT_TRUE(std::abs(off_axis - 0.1) < 1e-9 || along < 1e-9 ||
                    along > branch.length - 1e-9);
    }
}

TEST(Primitives, BoundsHoldTheShape) {
    const Primitive shapes[] = {
        MakeBox({1.0, 2.0, 0.5}, {1.0, 0.3, 0.5}, 0.7),
        MakeEllipsoid({-1.0, 0.0, 3.0}, {2.0, 1.0, 0.5}, -0.4),
        MakeCylinder({0.0, -2.0, 1.0}, {0.5, 2.0, 1.4}, 0.1),
        MakeDisk({0.0, 0.0, -0.2}, 1.5, 0.7, 1.0),
    };
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (const Primitive& s : shapes) {
        Vec3 lo, hi;
        Bounds(s, &lo, &hi);
        for (int k = 0; k < 300; ++k) {
            const Ray ray = RayTo({20.0 * u(rng), 20.0 * u(rng), 20.0}, s.a);
            const Interval in = Intersect(s, ray);
            ASSERT_FALSE(in.Empty());
            const Vec3 p = ray.At(in.enter);
            EXPECT_GE(p.x, lo.x - 1e-9);
            EXPECT_LE(p.x, hi.x + 1e-9);
            EXPECT_GE(p.y, lo.y - 1e-9);
            EXPECT_LE(p.y, hi.y + 1e-9);
            EXPECT_GE(p.z, lo.z - 1e-9);
            EXPECT_LE(p.z, hi.z + 1e-9);
        }
    }
}

}  // namespace
}  // namespace undergrowth::sim
