// Voxel penetration statistics (the paper's future work, Sec. IX): per field, a column of
// voxels from the ground up to the robot's height counts the beams that ended in each voxel
// (hits, counted in Insert) and the beams that passed through it (passes, traced here with a
// 3D traversal from the sensor to each return). Vegetation lets beams through, rock and wood
// do not.
//
// Only the last map.trace_length metres of a beam are traced, and a field counts passes only
// when its element holds any hit; one traversal of the fields, with the circular buffer's
// storage indices followed incrementally, so a field crossed costs a few operations.
#include <algorithm>
#include <cmath>

#include "undergrowth/core/limits.hpp"
#include "undergrowth/memory/grid_map.hpp"

namespace undergrowth::memory {

// Inlined into TraceBeam, its only caller.
[[gnu::always_inline]] inline void GridMap::CountPassAt(std::size_t s, float z0, float z1) {
    const float ground = ground_z_[s];  // the compact copy: no visit to the field itself
    if (!std::isfinite(ground)) return;
    const float band = static_cast<float>(config_.scan.ground_band);
    const float lo = std::max(std::min(z0, z1) - ground, band);
    const float hi = std::max(z0, z1) - ground;
    if (!(hi >= lo)) return;
    // lo >= band > 0 and hi >= lo: both quotients are positive, so truncation is the floor;
    // clamped in double before the casts, so far-off heights cannot overflow an int.
    const double top = vox_ - 1;
    const int k0 = static_cast<int>(std::min(top + 1.0, lo / vsize_));
    const int k1 = static_cast<int>(std::min(top, hi / vsize_));
    std::uint16_t* p = passes_.data() + s * vox_;
    for (int k = k0; k <= k1; ++k) {
        if (p[k] == 65535) {
            p[k] /= 2;
            hits_[s * vox_ + k] /= 2;
        }
        ++p[k];
    }
}

// One traversal of the fields the beam's last stretch crosses (Amanatides and Woo), in order,
// up to the return's own field, which holds its hit. The storage row and column follow the
// field row and column incrementally (the circular buffer wraps), and a field counts a pass
// only when its element holds any hit: vegetation and obstacles, not bare ground.
void GridMap::TraceBeam(const Vec3& from, const Vec3& to) {
    const double dx = to.x - from.x;
    const double dy = to.y - from.y;
    const double length = std::sqrt(dx * dx + dy * dy);
    if (!(length > res_)) return;
    const double t0 = std::max(0.0, 1.0 - config_.map.trace_length / length);
    // Field coordinates: u along x (columns), v along y (rows), one unit per field.
    const double ua = (from.x + t0 * dx - ox_) / res_;
    const double va = (from.y + t0 * dy - oy_) / res_;
    const double ub = (to.x - ox_) / res_;
    const double vb = (to.y - oy_) / res_;
    const double za = from.z + t0 * (to.z - from.z);
    const double zb = to.z;
    const double du = ub - ua;
    const double dv = vb - va;
    auto c = static_cast<long>(std::floor(ua));
    auto r = static_cast<long>(std::floor(va));
    const auto c1 = static_cast<long>(std::floor(ub));
    const auto r1 = static_cast<long>(std::floor(vb));
    // The traversal stays within the box of its first and last fields (but for rounding where
    // the return lies on a field's edge), so a box that holds no element with a hit, or lies
    // outside the map, has nothing to count: about half the beams, over bare ground.
    if (!BoxHoldsHits(std::min(r, r1), std::max(r, r1), std::min(c, c1), std::max(c, c1))) return;
    const int sc = du > 0 ? 1 : -1;
    const int sr = dv > 0 ? 1 : -1;
    const double inf = 1e30;
    const double step_u = du != 0.0 ? 1.0 / std::abs(du) : inf;
    const double step_v = dv != 0.0 ? 1.0 / std::abs(dv) : inf;
    double next_u = du != 0.0 ? ((du > 0 ? c + 1.0 : static_cast<double>(c)) - ua) / du : inf;
    double next_v = dv != 0.0 ? ((dv > 0 ? r + 1.0 : static_cast<double>(r)) - va) / dv : inf;
    // Storage coordinates of (r, c), valid while the field is inside the map; they wrap
    // around at one end only, the one the beam heads for.
    const long n = n_;
    const auto un = static_cast<unsigned long>(n);
    auto wrap = [n](long k) { return ((k % n) + n) % n; };
    long store_r = wrap(r + row0_);
    long store_c = wrap(c + col0_);
    const long wrap_c_at = sc > 0 ? n : -1;
    const long wrap_c_to = sc > 0 ? 0 : n - 1;
    const long wrap_r_at = sr > 0 ? n : -1;
    const long wrap_r_to = sr > 0 ? 0 : n - 1;
    double t = 0.0;
    const long steps = std::labs(c1 - c) + std::labs(r1 - r) + 1;
    for (long step = 0; step < steps; ++step) {
        if (c == c1 && r == r1) return;  // the return's own field: a hit, not a pass
        const double t_out = std::min({next_u, next_v, 1.0});
        // Inside the map (negative values wrap to huge unsigned ones)?
        if (static_cast<unsigned long>(c) < un && static_cast<unsigned long>(r) < un) {
            const std::size_t element = element_of_row_[static_cast<std::size_t>(store_r)] +
                                        element_of_col_[static_cast<std::size_t>(store_c)];
            if (element_hits_[element]) {
                CountPassAt(static_cast<std::size_t>(store_r * n + store_c),
                            static_cast<float>(za + t * (zb - za)),
                            static_cast<float>(za + t_out * (zb - za)));
            }
        }
        if (t_out >= 1.0) return;
        t = t_out;
        if (next_u < next_v) {
            c += sc;
            store_c += sc;
            if (store_c == wrap_c_at) store_c = wrap_c_to;
            next_u += step_u;
        } else {
            r += sr;
            store_r += sr;
            if (store_r == wrap_r_at) store_r = wrap_r_to;
            next_v += step_v;
        }
    }
}

bool GridMap::BoxHoldsHits(long r0, long r1, long c0, long c1) const {
    const long n = n_;
    if (r1 < 0 || c1 < 0 || r0 >= n || c0 >= n) return false;
    // Field index -> element index is k / e_, as element_of_col_ holds it.
    auto element = [&](long k) {
        return static_cast<long>(
            element_of_col_[static_cast<std::size_t>(std::clamp(k, 0L, n - 1))]);
    };
    const long w = n / e_ + 1;
    const long ra = element(r0);
    const long rb = element(r1) + 1;
    const long ca = element(c0);
    const long cb = element(c1) + 1;
    const std::int32_t* s = hit_sums_.data();
    return s[rb * w + cb] - s[ra * w + cb] - s[rb * w + ca] + s[ra * w + ca] > 0;
}

void GridMap::TracePasses(const MapFrame& frame) {
    if (config_.map.trace_length <= 0.0) return;
    // Summed-area table of the elements that hold hits, by field-index element (row, column):
    // hit_sums_[(i + 1) * w + (j + 1)] counts them over rows 0..i and columns 0..j.
    const long elements = n_ / e_;
    const long w = elements + 1;
    hit_sums_.assign(static_cast<std::size_t>(w * w), 0);
    for (long i = 0; i < elements; ++i) {
        const auto store_r = static_cast<std::size_t>((i * e_ + row0_) % n_);
        std::int32_t row = 0;
        for (long j = 0; j < elements; ++j) {
            const auto store_c = static_cast<std::size_t>((j * e_ + col0_) % n_);
            row += element_hits_[element_of_row_[store_r] + element_of_col_[store_c]] != 0 ? 1 : 0;
            hit_sums_[static_cast<std::size_t>((i + 1) * w + j + 1)] =
                hit_sums_[static_cast<std::size_t>(i * w + j + 1)] + row;
        }
    }
    const auto every = static_cast<std::size_t>(config_.map.trace_every);
    for (std::size_t i = 0; i < frame.n; i += every) {  // the same beams as the hits
        const float* p = frame.xyz + 3 * i;
        if (!InWorld(p[0], p[1], p[2])) continue;
        if (static_cast<PointClass>(frame.label[i]) == PointClass::kUnknown) continue;
        TraceBeam(frame.sensor, {p[0], p[1], p[2]});
    }
}

}  // namespace undergrowth::memory
