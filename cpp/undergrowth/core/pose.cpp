#include "undergrowth/core/pose.hpp"

#include <cmath>
#include <sstream>

#include "undergrowth/core/limits.hpp"

namespace undergrowth {

Pose Pose::FromMatrix(const double* m) {
    Pose p;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) p.r[3 * i + j] = m[4 * i + j];
        p.t[i] = m[4 * i + 3];
    }
    return p;
}

Pose Pose::FromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
    const double cr = std::cos(roll), sr = std::sin(roll);
    const double cp = std::cos(pitch), sp = std::sin(pitch);
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    Pose p;
    p.r = {cy * cp,
           cy * sp * sr - sy * cr,
           cy * sp * cr + sy * sr,
           sy * cp,
           sy * sp * sr + cy * cr,
           sy * sp * cr - cy * sr,
           -sp,
           cp * sr,
           cp * cr};
    p.t = {x, y, z};
    return p;
}

Pose Pose::operator*(const Pose& b) const {
    Pose c;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            c.r[3 * i + j] =
                r[3 * i] * b.r[j] + r[3 * i + 1] * b.r[3 + j] + r[3 * i + 2] * b.r[6 + j];
        }
        c.t[i] = r[3 * i] * b.t[0] + r[3 * i + 1] * b.t[1] + r[3 * i + 2] * b.t[2] + t[i];
    }
    return c;
}

Pose Pose::Inverse() const {
    Pose inv;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) inv.r[3 * i + j] = r[3 * j + i];
    }
    for (int i = 0; i < 3; ++i) {
        inv.t[i] = -(inv.r[3 * i] * t[0] + inv.r[3 * i + 1] * t[1] + inv.r[3 * i + 2] * t[2]);
    }
    return inv;
}

double Pose::Yaw() const { return std::atan2(r[3], r[0]); }

Pose Pose::Tilt() const {
    const double yaw = Yaw();
    Pose unyaw = FromXyzRpy(0, 0, 0, 0, 0, -yaw);
    Pose rot = *this;
    rot.t = {0, 0, 0};
    return unyaw * rot;
}

std::array<double, 16> Pose::Matrix() const {
    return {r[0], r[1], r[2], t[0], r[3], r[4], r[5], t[1], r[6], r[7], r[8], t[2], 0, 0, 0, 1};
}

std::string CheckRigid(const double* m, const char* name) {
    for (int k = 0; k < 16; ++k) {
        if (!std::isfinite(m[k])) return std::string(name) + ": must be finite";
    }
    if (!InWorld(m[3], m[7], m[11])) {
        std::ostringstream os;
        os << name << ": translation (" << m[3] << ", " << m[7] << ", " << m[11] << ") is beyond "
           << kMaxCoordinate
           << " m; shift georeferenced poses to a local origin (map storage is float32)";
        return os.str();
    }
    if (std::abs(m[12]) > 1e-9 || std::abs(m[13]) > 1e-9 || std::abs(m[14]) > 1e-9 ||
        std::abs(m[15] - 1.0) > 1e-9) {
        return std::string(name) + ": last row must be [0, 0, 0, 1]";
    }
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            double dot = 0.0;
            for (int k = 0; k < 3; ++k) dot += m[4 * k + i] * m[4 * k + j];
            if (std::abs(dot - (i == j ? 1.0 : 0.0)) > 1e-5) {
                return std::string(name) + ": rotation part is not orthonormal (R^T R != I)";
            }
        }
    }
    const double det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
                       m[2] * (m[4] * m[9] - m[5] * m[8]);
    if (det < 0.0) return std::string(name) + ": rotation part is a reflection (det < 0)";
    return {};
}

}  // namespace undergrowth
