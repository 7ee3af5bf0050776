#include "undergrowth/scan/column.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace undergrowth::scan {
namespace {

constexpr double kParallelEps = 1e-12;

// Clips the parameter interval [lo, hi] of foot + s * dir to lo_b <= coord <= hi_b.
void ClipSlab(double foot, double dir, double lo_b, double hi_b, double* lo, double* hi) {
    if (std::abs(dir) < kParallelEps) {
        if (foot < lo_b || foot > hi_b) *lo = std::numeric_limits<double>::infinity();
        return;
    }
    double a = (lo_b - foot) / dir;
    double b = (hi_b - foot) / dir;
    if (a > b) std::swap(a, b);
    *lo = std::max(*lo, a);
    *hi = std::min(*hi, b);
}

}  // namespace

double GroundReferenceS(double foot_x, double foot_y, double dir_x, double dir_y,
                        const VehicleParams& vehicle) {
    const double x0 = vehicle.RearX();
    const double x1 = vehicle.front_x;
    const double y0 = -vehicle.HalfWidth();
    const double y1 = vehicle.HalfWidth();
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    ClipSlab(foot_x, dir_x, x0, x1, &lo, &hi);
    ClipSlab(foot_y, dir_y, y0, y1, &lo, &hi);
    if (lo <= hi) return hi;
    // The line misses the footprint: take the farthest corner along the line.
    double best = -std::numeric_limits<double>::infinity();
    for (double cx : {x0, x1}) {
        for (double cy : {y0, y1}) {
            best = std::max(best, (cx - foot_x) * dir_x + (cy - foot_y) * dir_y);
        }
    }
    return best;
}

bool PrincipalDirection(const double* dx, const double* dy, std::size_t n, double* dir_x,
                        double* dir_y) {
    double sxx = 0.0;
    double sxy = 0.0;
    double syy = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        sxx += dx[i] * dx[i];
        sxy += dx[i] * dy[i];
        syy += dy[i] * dy[i];
    }
    if (!(sxx + syy > 1e-18)) return false;
    // Eigenvector of the larger eigenvalue of [[sxx, sxy], [sxy, syy]].
    const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
    double ux = std::cos(angle);
    double uy = std::sin(angle);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += dx[i] * ux + dy[i] * uy;
    if (sum < 0.0) {
        ux = -ux;
        uy = -uy;
    }
    *dir_x = ux;
    *dir_y = uy;
    return true;
}

ColumnFrame MakeColumnFrame(double sensor_x, double sensor_y, double sensor_z, double dir_x,
                            double dir_y, const VehicleParams& vehicle) {
    ColumnFrame f;
    f.foot_x = sensor_x;
    f.foot_y = sensor_y;
    f.sensor_z = sensor_z;
    const double norm = std::hypot(dir_x, dir_y);
    f.dir_x = norm > 0.0 ? dir_x / norm : 1.0;
    f.dir_y = norm > 0.0 ? dir_y / norm : 0.0;
    f.gr0_s = GroundReferenceS(f.foot_x, f.foot_y, f.dir_x, f.dir_y, vehicle);
    return f;
}

}  // namespace undergrowth::scan
