// Rigid transforms: a rotation matrix and a translation, as 4x4 homogeneous poses a_T_b map
// coordinates in frame b to frame a (DESIGN.md).
#pragma once

#include <array>
#include <string>

#include "undergrowth/core/views.hpp"

namespace undergrowth {

struct Pose {
    std::array<double, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< rotation, row-major
    std::array<double, 3> t{0, 0, 0};                    ///< [m] translation

    /// From a row-major 4x4 matrix (the last row is not read; see CheckRigid).
    static Pose FromMatrix(const double* m);
    /// From translation [m] and roll, pitch, yaw [rad]: R = Rz(yaw) Ry(pitch) Rx(roll).
    static Pose FromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw);

    Vec3 Apply(const Vec3& p) const {
        return {r[0] * p.x + r[1] * p.y + r[2] * p.z + t[0],
                r[3] * p.x + r[4] * p.y + r[5] * p.z + t[1],
                r[6] * p.x + r[7] * p.y + r[8] * p.z + t[2]};
    }
    Vec3 Rotate(const Vec3& p) const {
        return {r[0] * p.x + r[1] * p.y + r[2] * p.z, r[3] * p.x + r[4] * p.y + r[5] * p.z,
                r[6] * p.x + r[7] * p.y + r[8] * p.z};
    }
    Pose operator*(const Pose& b) const;
    Pose Inverse() const;
    /// [rad] heading: the angle of the x axis in the world's xy plane.
    double Yaw() const;
    /// The rotation without its heading: Rz(yaw)^T R, which takes vehicle coordinates to the
    /// gravity-aligned vehicle frame (same origin and heading, z vertical).
    Pose Tilt() const;
    std::array<double, 16> Matrix() const;
};

/// Empty if the row-major 4x4 matrix m is a finite rigid transform; else what is wrong, with
/// `name` first ("pose: rotation part is not orthonormal").
std::string CheckRigid(const double* m, const char* name);

}  // namespace undergrowth
