// Voxel penetration statistics (the paper's future work, Sec. IX): per field, a column of
// voxels from the ground up to the robot's height counts the beams that ended in each voxel
// (hits, counted in Insert) and the beams that passed through it (passes, traced here with a
// 3D traversal from the sensor to each return). Vegetation lets beams through, rock and wood
// do not.
//
// Only the last map.trace_length metres of a beam are traced, and only through elements that
// hold any hit (a two-level traversal: elements, then the fields of the elements that matter),
// so a frame costs little more than one step per element crossed.
#include <algorithm>
#include <cmath>

#include "undergrowth/core/limits.hpp"
#include "undergrowth/memory/grid_map.hpp"

namespace undergrowth::memory {
namespace {

// Visits the cells of a square grid (side `cell`) that the segment (u0, v0)-(u1, v1) crosses,
// in order, as visit(i, j, t_in, t_out) with t the segment parameter in [0, 1]. Returns early
// when visit returns false.
template <class Visit>
void Traverse(double u0, double v0, double u1, double v1, double cell, Visit visit) {
    const double du = u1 - u0;
    const double dv = v1 - v0;
    auto i = static_cast<long>(std::floor(u0 / cell));
    auto j = static_cast<long>(std::floor(v0 / cell));
    const long i1 = static_cast<long>(std::floor(u1 / cell));
    const long j1 = static_cast<long>(std::floor(v1 / cell));
    const int si = du > 0 ? 1 : -1;
    const int sj = dv > 0 ? 1 : -1;
    const double inf = 1e30;
    const double step_u = du != 0.0 ? cell / std::abs(du) : inf;
    const double step_v = dv != 0.0 ? cell / std::abs(dv) : inf;
    double next_u = du != 0.0 ? ((du > 0 ? (i + 1) * cell : i * cell) - u0) / du : inf;
    double next_v = dv != 0.0 ? ((dv > 0 ? (j + 1) * cell : j * cell) - v0) / dv : inf;
    double t = 0.0;
    for (int guard = 0; guard < 100000; ++guard) {
        const double t_out = std::min({next_u, next_v, 1.0});
        if (!visit(i, j, t, t_out) || (i == i1 && j == j1) || t_out >= 1.0) return;
        t = t_out;
        if (next_u < next_v) {
            i += si;
            next_u += step_u;
        } else {
            j += sj;
            next_v += step_v;
        }
    }
}

}  // namespace

void GridMap::CountPass(Index idx, float z0, float z1) {
    const std::size_t s = Storage(idx);
    const float ground = ground_z_[s];  // the compact copy: no visit to the field itself
    if (!std::isfinite(ground)) return;
    const float band = static_cast<float>(config_.scan.ground_band);
    const float lo = std::max(std::min(z0, z1) - ground, band);
    const float hi = std::max(z0, z1) - ground;
    if (!(hi >= lo)) return;
    // Clamped in double before the casts, so far-off heights cannot overflow an int.
    const double top = vox_ - 1;
    const int k0 = static_cast<int>(std::min(top + 1.0, std::max(0.0, std::floor(lo / vsize_))));
    const int k1 = static_cast<int>(std::min(top, std::max(-1.0, std::floor(hi / vsize_))));
    for (int k = k0; k <= k1; ++k) {
        std::uint16_t& p = passes_[s * vox_ + k];
        if (p == 65535) {
            p /= 2;
            hits_[s * vox_ + k] /= 2;
        }
        ++p;
    }
}

void GridMap::TraceBeam(const Vec3& from, const Vec3& to) {
    // Field coordinates: u along x, v along y, one unit per field.
    const double dx = to.x - from.x;
    const double dy = to.y - from.y;
    const double length = std::sqrt(dx * dx + dy * dy);
    if (!(length > res_)) return;
    const double t0 = std::max(0.0, 1.0 - config_.map.trace_length / length);
    const double ua = (from.x + t0 * dx - ox_) / res_;
    const double va = (from.y + t0 * dy - oy_) / res_;
    const double ub = (to.x - ox_) / res_;
    const double vb = (to.y - oy_) / res_;
    const double za = from.z + t0 * (to.z - from.z);
    const double zb = to.z;
    const long end_col = static_cast<long>(std::floor(ub));
    const long end_row = static_cast<long>(std::floor(vb));
    auto z_at = [&](double t) { return static_cast<float>(za + t * (zb - za)); };
    Traverse(ua, va, ub, vb, static_cast<double>(e_),
             [&](long ei, long ej, double t_in, double t_out) {
                 if (ei < 0 || ej < 0 || ei >= n_ / e_ || ej >= n_ / e_)
                     return true;  // outside the map
                 const Index corner{static_cast<int>(ej * e_), static_cast<int>(ei * e_)};
                 if (!element_hits_[StorageElement(Storage(corner))])
                     return true;  // nothing to pass
                 // The fields of this element, on the sub-segment [t_in, t_out].
                 const double u0 = ua + t_in * (ub - ua), v0 = va + t_in * (vb - va);
                 const double u1 = ua + t_out * (ub - ua), v1 = va + t_out * (vb - va);
                 Traverse(u0, v0, u1, v1, 1.0, [&](long c, long r, double s_in, double s_out) {
                     if (c == end_col && r == end_row)
                         return false;  // the return's own field: a hit
                     if (c < ei * e_ || r < ej * e_ || c >= (ei + 1) * e_ || r >= (ej + 1) * e_) {
                         return true;  // rounding at the element border
                     }
                     const double ta = t_in + s_in * (t_out - t_in);
                     const double tb = t_in + s_out * (t_out - t_in);
                     CountPass({static_cast<int>(r), static_cast<int>(c)}, z_at(ta), z_at(tb));
                     return true;
                 });
                 return true;
             });
}

void GridMap::TracePasses(const MapFrame& frame) {
    if (config_.map.trace_length <= 0.0) return;
    const auto every = static_cast<std::size_t>(config_.map.trace_every);
    for (std::size_t i = 0; i < frame.n; i += every) {  // the same beams as the hits
        const float* p = frame.xyz + 3 * i;
        if (!InWorld(p[0], p[1], p[2])) continue;
        if (static_cast<PointClass>(frame.label[i]) == PointClass::kUnknown) continue;
        TraceBeam(frame.sensor, {p[0], p[1], p[2]});
    }
}

}  // namespace undergrowth::memory
