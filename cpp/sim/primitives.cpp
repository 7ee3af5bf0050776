#include "sim/primitives.hpp"

#include <algorithm>
#include <cmath>

namespace undergrowth::sim {
namespace {

// The ray in a shape's own frame: centred on c, yaw undone.
Ray ToLocal(const Ray& ray, Vec3 c, double cos_yaw, double sin_yaw) {
    return {RotateZ(ray.origin - c, cos_yaw, -sin_yaw), RotateZ(ray.dir, cos_yaw, -sin_yaw)};
}

// Roots of a t^2 + 2 b t + c = 0 as an interval; empty without real roots.
Interval Quadratic(double a, double b, double c) {
    const double disc = b * b - a * c;
    if (disc < 0.0 || a <= 0.0) return {};
    const double root = std::sqrt(disc);
    return {(-b - root) / a, (-b + root) / a};
}

Interval IntersectDisk(const Primitive& p, const Ray& ray) {
    if (ray.dir.z == 0.0) return {};
    const double t = (p.a.z - ray.origin.z) / ray.dir.z;
    const Vec3 q = RotateZ(ray.At(t) - p.a, p.cos_yaw, -p.sin_yaw);
    const double u = std::isinf(p.b.x) ? 0.0 : q.x / p.b.x;
    const double v = std::isinf(p.b.y) ? 0.0 : q.y / p.b.y;
    if (u * u + v * v > 1.0) return {};
    return {t, t};
}

Interval IntersectBox(const Primitive& p, const Ray& ray) {
    const Ray r = ToLocal(ray, p.a, p.cos_yaw, p.sin_yaw);
    const double o[3] = {r.origin.x, r.origin.y, r.origin.z};
    const double d[3] = {r.dir.x, r.dir.y, r.dir.z};
    const double h[3] = {p.b.x, p.b.y, p.b.z};
    Interval in{-kInf, kInf};
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
            if (std::abs(o[k]) > h[k]) return {};
            continue;
        }
        const double ta = (-h[k] - o[k]) / d[k];
        const double tb = (h[k] - o[k]) / d[k];
        in.enter = std::max(in.enter, std::min(ta, tb));
        in.exit = std::min(in.exit, std::max(ta, tb));
    }
    return in;
}

Interval IntersectEllipsoid(const Primitive& p, const Ray& ray) {
    const Ray r = ToLocal(ray, p.a, p.cos_yaw, p.sin_yaw);
    const Vec3 o{r.origin.x / p.b.x, r.origin.y / p.b.y, r.origin.z / p.b.z};
    const Vec3 d{r.dir.x / p.b.x, r.dir.y / p.b.y, r.dir.z / p.b.z};
    return Quadratic(Dot(d, d), Dot(o, d), Dot(o, o) - 1.0);
}

Interval IntersectCylinder(const Primitive& p, const Ray& ray) {
    const Vec3 m = ray.origin - p.a;
    const double m_axial = Dot(m, p.axis);
    const double d_axial = Dot(ray.dir, p.axis);
    // Side: the distance of the line from the axis is below the radius.
    const Vec3 m_perp = m - m_axial * p.axis;
    const Vec3 d_perp = ray.dir - d_axial * p.axis;
    Interval side{-kInf, kInf};
    const double a = Dot(d_perp, d_perp);
    if (a > 1e-18) {
        side = Quadratic(a, Dot(m_perp, d_perp), Dot(m_perp, m_perp) - p.radius * p.radius);
    } else if (Dot(m_perp, m_perp) > p.radius * p.radius) {
        return {};
    }
    // Caps: the axial coordinate lies in [0, length].
    Interval caps{-kInf, kInf};
    if (d_axial != 0.0) {
        const double ta = -m_axial / d_axial;
        const double tb = (p.length - m_axial) / d_axial;
        caps = {std::min(ta, tb), std::max(ta, tb)};
    } else if (m_axial < 0.0 || m_axial > p.length) {
        return {};
    }
    return {std::max(side.enter, caps.enter), std::min(side.exit, caps.exit)};
}

}  // namespace

Primitive MakeDisk(Vec3 center, double rx, double ry, double yaw) {
    Primitive p;
    p.shape = Shape::kDisk;
    p.a = center;
    p.b = {rx, ry, 0.0};
    p.yaw = yaw;
    p.cos_yaw = std::cos(yaw);
    p.sin_yaw = std::sin(yaw);
    return p;
}

Primitive MakeBox(Vec3 center, Vec3 half, double yaw) {
    Primitive p = MakeDisk(center, 0.0, 0.0, yaw);
    p.shape = Shape::kBox;
    p.b = half;
    return p;
}

Primitive MakeEllipsoid(Vec3 center, Vec3 radii, double yaw) {
    Primitive p = MakeBox(center, radii, yaw);
    p.shape = Shape::kEllipsoid;
    return p;
}

Primitive MakeCylinder(Vec3 p0, Vec3 p1, double radius) {
    Primitive p;
    p.shape = Shape::kCylinder;
    p.a = p0;
    p.b = p1;
    p.radius = radius;
    p.length = Norm(p1 - p0);
    p.axis = p.length > 0.0 ? (1.0 / p.length) * (p1 - p0) : Vec3{0.0, 0.0, 1.0};
    return p;
}

Interval Intersect(const Primitive& p, const Ray& ray) {
    switch (p.shape) {
        case Shape::kDisk:
            return IntersectDisk(p, ray);
        case Shape::kBox:
            return IntersectBox(p, ray);
        case Shape::kEllipsoid:
            return IntersectEllipsoid(p, ray);
        case Shape::kCylinder:
            return IntersectCylinder(p, ray);
    }
    return {};
}

void Bounds(const Primitive& p, Vec3* lo, Vec3* hi) {
    if (p.shape == Shape::kCylinder) {
        // Per axis, the caps' extent is radius * sqrt(1 - axis_k^2).
        const Vec3 u = p.axis;
        const Vec3 e{p.radius * std::sqrt(std::max(0.0, 1.0 - u.x * u.x)),
                     p.radius * std::sqrt(std::max(0.0, 1.0 - u.y * u.y)),
                     p.radius * std::sqrt(std::max(0.0, 1.0 - u.z * u.z))};
        *lo = {std::min(p.a.x, p.b.x) - e.x, std::min(p.a.y, p.b.y) - e.y,
               std::min(p.a.z, p.b.z) - e.z};
        *hi = {std::max(p.a.x, p.b.x) + e.x, std::max(p.a.y, p.b.y) + e.y,
               std::max(p.a.z, p.b.z) + e.z};
        return;
    }
    // Disk, box, ellipsoid: the turned rectangle of half sizes (b.x, b.y) bounds the xy part.
    const double c = std::abs(p.cos_yaw);
    const double s = std::abs(p.sin_yaw);
    const Vec3 e{c * p.b.x + s * p.b.y, s * p.b.x + c * p.b.y, p.b.z};
    *lo = p.a - e;
    *hi = p.a + e;
}

}  // namespace undergrowth::sim
