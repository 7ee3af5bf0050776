#include "sim/heightfield.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/grid_walk.hpp"

namespace undergrowth::sim {
namespace {

constexpr int kBlock = 8;  // cells per block side of the coarse bound

void CheckSize(std::size_t got, std::size_t want, const char* name) {
    if (got != want) {
        throw std::invalid_argument(std::string("terrain ") + name + ": expected " +
                                    std::to_string(want) + " values, got " + std::to_string(got));
    }
}

// Fractions u in [0, 1] where lo < fa + u (fb - fa) < hi; empty when u0 >= u1.
std::pair<double, double> Band(double fa, double fb, double lo, double hi) {
    if (fa == fb) return (fa > lo && fa < hi) ? std::pair{0.0, 1.0} : std::pair{1.0, 0.0};
    const double ua = (lo - fa) / (fb - fa);
    const double ub = (hi - fa) / (fb - fa);
    return {std::max(0.0, std::min(ua, ub)), std::min(1.0, std::max(ua, ub))};
}

}  // namespace

struct Heightfield::Medium {
    double budget;     // optical depth at which the beam stops
    double tau = 0.0;  // optical depth travelled
};

Heightfield::Heightfield(TerrainData data) : data_(std::move(data)) {
    if (data_.nx < 2 || data_.ny < 2) throw std::invalid_argument("terrain: needs 2 x 2 nodes");
    if (!(data_.resolution > 0.0)) throw std::invalid_argument("terrain: resolution must be > 0");
    cx_ = data_.nx - 1;
    cy_ = data_.ny - 1;
    const auto cells = static_cast<std::size_t>(cx_) * cy_;
    CheckSize(data_.height.size(), static_cast<std::size_t>(data_.nx) * data_.ny, "height");
    CheckSize(data_.truth.size(), cells, "truth");
    CheckSize(data_.veg_height.size(), cells, "veg_height");
    CheckSize(data_.veg_density.size(), cells, "veg_density");
    CheckSize(data_.veg_material.size(), cells, "veg_material");
    x1_ = data_.x0 + cx_ * data_.resolution;
    y1_ = data_.y0 + cy_ * data_.resolution;
    bx_ = (cx_ + kBlock - 1) / kBlock;
    by_ = (cy_ + kBlock - 1) / kBlock;
    cell_hi_.assign(cells, 0.0F);
    block_hi_.assign(static_cast<std::size_t>(bx_) * by_, -kInf);
    z_lo_ = kInf;
    z_hi_ = -kInf;
    for (int j = 0; j < cy_; ++j) {
        for (int i = 0; i < cx_; ++i) {
            const float* row0 = &data_.height[static_cast<std::size_t>(j) * data_.nx + i];
            const float* row1 = row0 + data_.nx;
            const float lo = std::min({row0[0], row0[1], row1[0], row1[1]});
            const float hi = std::max({row0[0], row0[1], row1[0], row1[1]});
            const auto c = static_cast<std::size_t>(j) * cx_ + i;
            if (!std::isfinite(lo) || !std::isfinite(hi) || !(data_.veg_height[c] >= 0.0F)) {
                throw std::invalid_argument("terrain: heights must be finite, grass >= 0");
            }
            cell_hi_[c] = hi + data_.veg_height[c];
            float& b = block_hi_[static_cast<std::size_t>(j / kBlock) * bx_ + i / kBlock];
            b = std::max(b, cell_hi_[c]);
            z_lo_ = std::min<double>(z_lo_, lo);
            z_hi_ = std::max<double>(z_hi_, cell_hi_[c]);
        }
    }
}

int Heightfield::CellAt(double x, double y) const {
    if (!(x >= data_.x0 && x <= x1_ && y >= data_.y0 && y <= y1_)) return -1;
    const int i = std::min(static_cast<int>((x - data_.x0) / data_.resolution), cx_ - 1);
    const int j = std::min(static_cast<int>((y - data_.y0) / data_.resolution), cy_ - 1);
    return j * cx_ + i;
}

double Heightfield::Height(double x, double y) const {
    const int c = CellAt(x, y);
    if (c < 0) return std::nan("");
    return HeightInCell(c % cx_, c / cx_, x, y);
}

double Heightfield::HeightInCell(int i, int j, double x, double y) const {
    const double u = std::clamp((x - data_.x0) / data_.resolution - i, 0.0, 1.0);
    const double v = std::clamp((y - data_.y0) / data_.resolution - j, 0.0, 1.0);
    const float* row0 = &data_.height[static_cast<std::size_t>(j) * data_.nx + i];
    const float* row1 = row0 + data_.nx;
    // Lower-right triangle (00, 10, 11) where u >= v, upper-left (00, 01, 11) otherwise.
    if (u >= v) return row0[0] + u * (row0[1] - row0[0]) + v * (row1[1] - row0[1]);
    return row0[0] + v * (row1[0] - row0[0]) + u * (row1[1] - row1[0]);
}

TerrainHit Heightfield::March(const Ray& ray, double t0, double t1, double budget) const {
    TerrainHit hit;
    // The z band is widened a little so a ray grazing flat ground still crosses a cell.
    constexpr double kPad = 1e-3;  // [m]
    const Interval in =
        ClipToBox(ray, {data_.x0, data_.y0, z_lo_ - kPad}, {x1_, y1_, z_hi_ + kPad}, t0, t1);
    if (in.Empty()) return hit;
    Medium medium{budget};
    const double size = kBlock * data_.resolution;
    GridWalk walk(ray, in.enter, data_.x0, data_.y0, size, 0, bx_ - 1, 0, by_ - 1);
    double t = in.enter;
    for (;;) {
        const double t_out = std::min(walk.Exit(), in.exit);
        const double z_min = ray.origin.z + ray.dir.z * (ray.dir.z > 0.0 ? t : t_out);
        const float top = block_hi_[static_cast<std::size_t>(walk.iy()) * bx_ + walk.ix()];
        if (z_min <= top && MarchBlock(ray, t, t_out, walk.ix(), walk.iy(), &medium, &hit)) {
            return hit;
        }
        if (t_out >= in.exit || !walk.Step()) return hit;
        t = t_out;
    }
}

bool Heightfield::MarchBlock(const Ray& ray, double t0, double t1, int bx, int by, Medium* m,
                             TerrainHit* hit) const {
    const int lo_x = bx * kBlock;
    const int lo_y = by * kBlock;
    const int hi_x = std::min(lo_x + kBlock, cx_) - 1;
    const int hi_y = std::min(lo_y + kBlock, cy_) - 1;
    GridWalk walk(ray, t0, data_.x0, data_.y0, data_.resolution, lo_x, hi_x, lo_y, hi_y);
    double t = t0;
    for (;;) {
        const double t_out = std::min(walk.Exit(), t1);
        if (MarchCell(ray, t, t_out, walk.ix(), walk.iy(), m, hit)) return true;
        if (t_out >= t1 || !walk.Step()) return false;
        t = t_out;
    }
}

bool Heightfield::MarchCell(const Ray& ray, double ta, double tb, int i, int j, Medium* m,
                            TerrainHit* hit) const {
    const int cell = j * cx_ + i;
    const double z_min = ray.origin.z + ray.dir.z * (ray.dir.z > 0.0 ? ta : tb);
    if (z_min > cell_hi_[cell]) return false;
    const Vec3 pa = ray.At(ta);
    const Vec3 pb = ray.At(tb);
    const double fa = pa.z - HeightInCell(i, j, pa.x, pa.y);
    const double fb = pb.z - HeightInCell(i, j, pb.x, pb.y);
    // Where the ray crosses the cell's diagonal u = v, the surface under it bends.
    const double inv = 1.0 / data_.resolution;
    const double ga = (pa.x - pa.y - data_.x0 + data_.y0) * inv - i + j;
    const double gb = (pb.x - pb.y - data_.x0 + data_.y0) * inv - i + j;
    if ((ga > 0.0) != (gb > 0.0) && ga != gb) {
        const double tm = ta + (tb - ta) * ga / (ga - gb);
        const Vec3 pm = ray.At(tm);
        const double fm = pm.z - HeightInCell(i, j, pm.x, pm.y);
        return MarchPiece(ta, tm, fa, fm, cell, m, hit) || MarchPiece(tm, tb, fm, fb, cell, m, hit);
    }
    return MarchPiece(ta, tb, fa, fb, cell, m, hit);
}

// One piece of the ray over one triangle: f = height of the ray over the ground, linear in t.
bool Heightfield::MarchPiece(double ta, double tb, double fa, double fb, int cell, Medium* m,
                             TerrainHit* hit) const {
    if (fa <= 0.0) {  // starts on or below the ground
        *hit = {ta, false, cell};
        return true;
    }
    const double h = data_.veg_height[cell];
    const double density = data_.veg_density[cell];
    if (h > 0.0 && density > 0.0 && tb > ta) {
        const auto [u0, u1] = Band(fa, fb, 0.0, h);
        const double tau = density * (u1 - u0) * (tb - ta);
        if (u1 > u0 && m->tau + tau >= m->budget) {
            *hit = {ta + u0 * (tb - ta) + (m->budget - m->tau) / density, true, cell};
            return true;
        }
        if (u1 > u0) m->tau += tau;
    }
    if (fb <= 0.0) {
        *hit = {ta + (tb - ta) * fa / (fa - fb), false, cell};
        return true;
    }
    return false;
}

}  // namespace undergrowth::sim
