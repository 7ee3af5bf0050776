// Convex shapes the world's objects are made of, and their exact intersections with rays.
//
// All coordinates are in the world frame (z up) [m]. Every shape is convex, so a ray meets it
// in one interval of ray parameters: entry and exit [m], equal for the flat disk.
#pragma once

#include <cstdint>

#include "sim/geometry.hpp"

namespace undergrowth::sim {

enum class Shape : std::uint8_t {
    kDisk = 0,       ///< A horizontal elliptic disk (a plane patch; infinite radii: a plane).
    kBox = 1,        ///< A box turned by yaw about z.
    kEllipsoid = 2,  ///< An ellipsoid turned by yaw about z.
    kCylinder = 3,   ///< A capped cylinder between two axis end points, any orientation.
};

/// One convex shape. Build it with the Make* functions, which precompute the derived members.
struct Primitive {
    Shape shape = Shape::kBox;
    Vec3 a;               ///< [m] centre (disk, box, ellipsoid) or first axis end (cylinder).
    Vec3 b;               ///< [m] half extents (box), radii (ellipsoid; disk: x, y) or the
                          ///< second axis end (cylinder), along the shape's own axes.
    double radius = 0.0;  ///< [m] cylinder radius.
    double yaw = 0.0;     ///< [rad] turn about world z (disk, box, ellipsoid).
    // Derived: cos and sin of yaw; the cylinder's unit axis and length [m].
    double cos_yaw = 1.0;
    double sin_yaw = 0.0;
    Vec3 axis;
    double length = 0.0;
};

/// A horizontal disk at height center.z with radii (rx, ry) [m] along its own x, y axes.
Primitive MakeDisk(Vec3 center, double rx, double ry, double yaw);
/// A box with half extents `half` [m] along its own axes, turned by yaw [rad] about z.
Primitive MakeBox(Vec3 center, Vec3 half, double yaw);
/// An ellipsoid with radii [m] along its own axes, turned by yaw [rad] about z.
Primitive MakeEllipsoid(Vec3 center, Vec3 radii, double yaw);
/// A cylinder of `radius` [m] from p0 to p1 [m], with flat caps.
Primitive MakeCylinder(Vec3 p0, Vec3 p1, double radius);

/// Entry and exit parameters [m] of the ray's line with the shape (may be negative: behind
/// the origin); empty when they do not meet.
Interval Intersect(const Primitive& p, const Ray& ray);

/// World-frame axis-aligned bounds [m] of the shape.
void Bounds(const Primitive& p, Vec3* lo, Vec3* hi);

}  // namespace undergrowth::sim
