// Small value types of the simulator: vectors, rays, parameter intervals, rigid transforms.
#pragma once

#include <cmath>
#include <limits>

namespace undergrowth::sim {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

/// A point or direction [m] in the frame its owner names.
struct Vec3 {
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double Dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double Norm(Vec3 a) { return std::sqrt(Dot(a, a)); }
inline Vec3 Normalized(Vec3 a) { return (1.0 / Norm(a)) * a; }

/// A half-line origin + t dir, t >= 0 [m]; dir has unit length, so t is the range [m].
struct Ray {
    Vec3 origin;
    Vec3 dir;
    Vec3 At(double t) const { return origin + t * dir; }
};

/// A range [enter, exit] of ray parameters [m]; empty when enter > exit (or NaN).
struct Interval {
    double enter = kInf;
    double exit = -kInf;
    bool Empty() const { return !(enter <= exit); }
};

/// A rigid transform a_T_b: p_a = rotation p_b + translation. rotation is row-major.
struct Rigid {
    double r[9] = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    Vec3 t;

    Vec3 Rotate(Vec3 v) const {
        return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
                r[6] * v.x + r[7] * v.y + r[8] * v.z};
    }
    Vec3 Apply(Vec3 v) const { return Rotate(v) + t; }
};

/// Rotation by yaw [rad] about z, applied to the xy part of v.
inline Vec3 RotateZ(Vec3 v, double cos_yaw, double sin_yaw) {
    return {cos_yaw * v.x - sin_yaw * v.y, sin_yaw * v.x + cos_yaw * v.y, v.z};
}

}  // namespace undergrowth::sim
