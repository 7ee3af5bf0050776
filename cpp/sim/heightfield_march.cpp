// Marching a ray over the heightfield: a max pyramid skips tiles the ray passes above; in the
// cells below it, the ground is met exactly (piecewise planar) and the grass layer stops the
// beam once it has travelled its optical depth budget (Beer-Lambert).
#include <algorithm>
#include <utility>

#include "sim/grid_walk.hpp"
#include "sim/heightfield.hpp"

namespace undergrowth::sim {

struct Heightfield::Medium {
    Ray ray;
    double inv_dx, inv_dy;  // reciprocals of ray.dir.x, ray.dir.y
    bool up;                // the ray rises: its lowest point in a span is where it starts
    double budget;          // optical depth at which the beam stops
    double tau = 0.0;       // optical depth travelled
    double t_last = -kInf;  // [m] where the last cell was left ...
    double f_last = 0.0;    // [m] ... and the ray's height over the ground there
};

namespace {

// The part of the ray inside one cell: parameters [m] and points at both ends.
struct Span {
    double ta, tb;
    Vec3 pa, pb;
};

struct Grass {
    double h;        // [m] height over the ground
    double density;  // [1/m]
};

// Fractions u in [0, 1] where 0 < fa + u (fb - fa) < h; empty when u0 >= u1.
std::pair<double, double> Band(double fa, double fb, double h) {
    if (fa == fb) return (fa > 0.0 && fa < h) ? std::pair{0.0, 1.0} : std::pair{1.0, 0.0};
    const double inv = 1.0 / (fb - fa);
    const double ua = -fa * inv;
    const double ub = (h - fa) * inv;
    return {std::max(0.0, std::min(ua, ub)), std::min(1.0, std::max(ua, ub))};
}

// Ground height [m] at cell-local (u, v) in [0, 1]^2 of the cell whose first node is row0.
inline double Surface(const float* row0, int nx, double u, double v) {
    u = std::clamp(u, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0);
    const float* row1 = row0 + nx;
    // Lower-right triangle (00, 10, 11) where u >= v, upper-left (00, 01, 11) otherwise.
    if (u >= v) return row0[0] + u * (row0[1] - row0[0]) + v * (row1[1] - row0[1]);
    return row0[0] + v * (row1[0] - row0[0]) + u * (row1[1] - row1[0]);
}

// One piece of the ray over one triangle, f = height of the ray over the ground, linear in t
// from fa at ta to fb at tb. Grass of height h and density lies on the ground.
inline bool Piece(double ta, double tb, double fa, double fb, double h, double density, double* tau,
                  double budget, double* t_hit, bool* vegetation) {
    if (fa <= 0.0) {  // starts on or below the ground
        *t_hit = ta;
        return true;
    }
    if (density > 0.0 && std::min(fa, fb) < h && tb > ta) {
        const auto [u0, u1] = Band(fa, fb, h);
        if (u1 > u0) {
            const double step = density * (u1 - u0) * (tb - ta);
            if (*tau + step >= budget) {
                *t_hit = ta + u0 * (tb - ta) + (budget - *tau) / density;
                *vegetation = true;
                return true;
            }
            *tau += step;
        }
    }
    if (fb > 0.0) return false;
    *t_hit = ta + (tb - ta) * fa / (fa - fb);
    return true;
}

// Meets the ground or the grass of the cell whose node (0, 0) is row0, at world (cx, cy), over
// the span: true with *t_hit [m] (and *veg for grass) if the beam ends there.
template <class Medium>
bool Cross(const Span* s, const float* row0, int nx, double cx, double cy, double inv_res,
           const Grass& g, Medium* m, double* t_hit, bool* veg) {
    const double ua = (s->pa.x - cx) * inv_res, va = (s->pa.y - cy) * inv_res;
    const double ub = (s->pb.x - cx) * inv_res, vb = (s->pb.y - cy) * inv_res;
    // The surface is continuous: where the last cell was left, this one is entered.
    const double fa = s->ta == m->t_last ? m->f_last : s->pa.z - Surface(row0, nx, ua, va);
    const double fb = s->pb.z - Surface(row0, nx, ub, vb);
    m->t_last = s->tb;
    m->f_last = fb;
    // Where the ray crosses the cell's diagonal u = v, the surface under it bends.
    const double ga = ua - va, gb = ub - vb;
    if ((ga > 0.0) == (gb > 0.0) || ga == gb) {
        return Piece(s->ta, s->tb, fa, fb, g.h, g.density, &m->tau, m->budget, t_hit, veg);
    }
    const double f = ga / (ga - gb);
    const double tm = s->ta + (s->tb - s->ta) * f;
    const double fm = s->pa.z + f * (s->pb.z - s->pa.z) -
                      Surface(row0, nx, ua + f * (ub - ua), va + f * (vb - va));
    return Piece(s->ta, tm, fa, fm, g.h, g.density, &m->tau, m->budget, t_hit, veg) ||
           Piece(tm, s->tb, fm, fb, g.h, g.density, &m->tau, m->budget, t_hit, veg);
}

}  // namespace

TerrainHit Heightfield::March(const Ray& ray, double t0, double t1, double budget) const {
    TerrainHit hit;
    // The z band is widened a little so a ray grazing flat ground still crosses a cell.
    constexpr double kPad = 1e-3;  // [m]
    const Interval in =
        ClipToBox(ray, {data_.x0, data_.y0, z_lo_ - kPad}, {x1_, y1_, z_hi_ + kPad}, t0, t1);
    if (in.Empty()) return hit;
    Medium m{ray, GridWalk::Reciprocal(ray.dir.x), GridWalk::Reciprocal(ray.dir.y), ray.dir.z > 0.0,
             budget};
    const Level& top = levels_.back();
    const int level = static_cast<int>(levels_.size()) - 1;
    if (level == 0) {
        MarchCells(in.enter, in.exit, 0, top.nx - 1, 0, top.ny - 1, &m, &hit);
    } else {
        MarchLevel(in.enter, in.exit, level, 0, top.nx - 1, 0, top.ny - 1, &m, &hit);
    }
    return hit;
}

// Walks the tiles [lo, hi] of a pyramid level >= 1 over [t0, t1], descending into each tile
// the ray does not pass above.
bool Heightfield::MarchLevel(double t0, double t1, int level, int lo_x, int hi_x, int lo_y,
                             int hi_y, Medium* m, TerrainHit* hit) const {
    const Level& l = levels_[level];
    const Level& f = levels_[level - 1];
    const Ray& ray = m->ray;
    GridWalk walk(ray, m->inv_dx, m->inv_dy, t0, data_.x0, data_.y0, l.size, l.inv_size, lo_x, hi_x,
                  lo_y, hi_y);
    double t = t0;
    for (;;) {
        const double t_out = std::min(walk.Exit(), t1);
        const int i = walk.ix();
        const int j = walk.iy();
        const double z_min = ray.origin.z + ray.dir.z * (m->up ? t : t_out);
        if (z_min <= l.hi[static_cast<std::size_t>(j) * l.nx + i]) {
            const int x0 = i * kTile, x1 = std::min(x0 + kTile, f.nx) - 1;
            const int y0 = j * kTile, y1 = std::min(y0 + kTile, f.ny) - 1;
            const bool found = level == 1 ? MarchCells(t, t_out, x0, x1, y0, y1, m, hit)
                                          : MarchLevel(t, t_out, level - 1, x0, x1, y0, y1, m, hit);
            if (found) return true;
        }
        if (t_out >= t1 || !walk.Step()) return false;
        t = t_out;
    }
}

// Walks the cells [lo, hi] over [t0, t1] and meets the ground or the grass in them.
bool Heightfield::MarchCells(double t0, double t1, int lo_x, int hi_x, int lo_y, int hi_y,
                             Medium* m, TerrainHit* hit) const {
    const Ray& ray = m->ray;
    const std::vector<float>& top = levels_[0].hi;
    GridWalk walk(ray, m->inv_dx, m->inv_dy, t0, data_.x0, data_.y0, data_.resolution, inv_res_,
                  lo_x, hi_x, lo_y, hi_y);
    double ta = t0;
    for (;;) {
        const double tb = std::min(walk.Exit(), t1);
        const int i = walk.ix();
        const int j = walk.iy();
        const int cell = j * cx_ + i;
        if (ray.origin.z + ray.dir.z * (m->up ? ta : tb) <= top[cell]) {
            const float* row0 = &data_.height[static_cast<std::size_t>(j) * data_.nx + i];
            const double h = data_.veg_height[cell];
            const Grass grass{h, h > 0.0 ? data_.veg_density[cell] : 0.0};
            Span span{ta, tb, ray.At(ta), ray.At(tb)};
            double t_hit = kInf;
            bool veg = false;
            if (Cross(&span, row0, data_.nx, data_.x0 + i * data_.resolution,
                      data_.y0 + j * data_.resolution, inv_res_, grass, m, &t_hit, &veg)) {
                *hit = {t_hit, veg, cell};
                return true;
            }
        }
        if (tb >= t1 || !walk.Step()) return false;
        ta = tb;
    }
}

}  // namespace undergrowth::sim
