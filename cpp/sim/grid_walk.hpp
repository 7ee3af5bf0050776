// Amanatides-Woo traversal of a regular 2D grid along the xy projection of a ray.
#pragma once

#include <algorithm>
#include <cmath>

#include "sim/geometry.hpp"

namespace undergrowth::sim {

/// Walks the cells [0, nx) x [0, ny) of square `cell` [m] cells whose corner (0, 0) is at
/// (x0, y0) [m], in the order the ray crosses them. Parameters are ray parameters t [m].
class GridWalk {
public:
    /// Starts in the cell that holds ray.At(t), clamped to the cell range [lo, hi] per axis.
    GridWalk(const Ray& ray, double t, double x0, double y0, double cell, int lo_x, int hi_x,
             int lo_y, int hi_y)
        : GridWalk(ray, Reciprocal(ray.dir.x), Reciprocal(ray.dir.y), t, x0, y0, cell, 1.0 / cell,
                   lo_x, hi_x, lo_y, hi_y) {}

    /// The same with the reciprocals of dir.x, dir.y and cell given (hot loops reuse them).
    GridWalk(const Ray& ray, double inv_dx, double inv_dy, double t, double x0, double y0,
             double cell, double inv_cell, int lo_x, int hi_x, int lo_y, int hi_y)
        : lo_x_(lo_x), hi_x_(hi_x), lo_y_(lo_y), hi_y_(hi_y) {
        const Vec3 p = ray.At(t);
        ix_ = Start(p.x - x0, ray.origin.x - x0, inv_dx, cell, inv_cell, lo_x, hi_x, &step_x_,
                    &next_x_, &delta_x_);
        iy_ = Start(p.y - y0, ray.origin.y - y0, inv_dy, cell, inv_cell, lo_y, hi_y, &step_y_,
                    &next_y_, &delta_y_);
    }

    /// 1 / d, infinite for d = 0 (an axis the ray does not move along).
    static double Reciprocal(double d) { return d != 0.0 ? 1.0 / d : kInf; }

    int ix() const { return ix_; }
    int iy() const { return iy_; }
    /// Ray parameter [m] at which the current cell is left.
    double Exit() const { return std::min(next_x_, next_y_); }
    /// Moves to the next cell; false once the walk has left the cell range.
    bool Step() {
        if (next_x_ < next_y_) {
            ix_ += step_x_;
            next_x_ += delta_x_;
        } else {
            iy_ += step_y_;
            next_y_ += delta_y_;
        }
        return ix_ >= lo_x_ && ix_ <= hi_x_ && iy_ >= lo_y_ && iy_ <= hi_y_;
    }

private:
    // p, o: the start point and the ray origin relative to the grid corner, one axis.
    static int Start(double p, double o, double inv_d, double cell, double inv_cell, int lo, int hi,
                     int* step, double* next, double* delta) {
        const int i = std::clamp(static_cast<int>(std::floor(p * inv_cell)), lo, hi);
        if (inv_d == kInf) {
            *step = 0;
            *next = kInf;
            *delta = kInf;
        } else if (inv_d > 0.0) {
            *step = 1;
            *next = ((i + 1) * cell - o) * inv_d;
            *delta = cell * inv_d;
        } else {
            *step = -1;
            *next = (i * cell - o) * inv_d;
            *delta = -cell * inv_d;
        }
        return i;
    }

    int lo_x_, hi_x_, lo_y_, hi_y_;
    int ix_ = 0, iy_ = 0;
    int step_x_ = 0, step_y_ = 0;
    double next_x_ = kInf, next_y_ = kInf;
    double delta_x_ = kInf, delta_y_ = kInf;
};

/// The ray parameters [m] inside the box [lo, hi] (slab test), intersected with [t0, t1].
inline Interval ClipToBox(const Ray& ray, Vec3 lo, Vec3 hi, double t0, double t1) {
    const double o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
    const double d[3] = {ray.dir.x, ray.dir.y, ray.dir.z};
    const double a[3] = {lo.x, lo.y, lo.z};
    const double b[3] = {hi.x, hi.y, hi.z};
    Interval in{t0, t1};
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
            if (o[k] < a[k] || o[k] > b[k]) return {};
            continue;
        }
        const double inv = 1.0 / d[k];
        const double ta = (a[k] - o[k]) * inv;
        const double tb = (b[k] - o[k]) * inv;
        in.enter = std::max(in.enter, std::min(ta, tb));
        in.exit = std::min(in.exit, std::max(ta, tb));
    }
    return in;
}

}  // namespace undergrowth::sim
