// Known-answer vertical scans made in code: a 2D ray caster in the plane of one column.
// The scene is a set of line segments in (s, z); a beam returns the nearest hit. "Grass"
// segments are permeable: each beam crossing one stops in it with a given probability.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "undergrowth/core/types.hpp"

namespace undergrowth::testing {

struct Segment {
    double s0, z0, s1, z1;
    double stop_probability = 1.0;  ///< 1: solid; < 1: permeable.
    int tag = 0;                    ///< which object of the scene (0: terrain).
};

struct Beam {
    double s, z;  ///< hit in the column plane
    int tag;      ///< object hit
};

class Scene2D {
public:
    void Add(double s0, double z0, double s1, double z1, int tag = 0, double stop = 1.0) {
        segments_.push_back({s0, z0, s1, z1, stop, tag});
    }
    /// Terrain polyline through (s_i, z_i).
    void Terrain(const std::vector<std::pair<double, double>>& nodes) {
        for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
            Add(nodes[i].first, nodes[i].second, nodes[i + 1].first, nodes[i + 1].second, 0);
        }
    }
    /// Axis-aligned box standing on z = base from s0 to s1, `height` tall.
    void Box(double s0, double s1, double base, double height, int tag) {
        Add(s0, base, s0, base + height, tag);
        Add(s0, base + height, s1, base + height, tag);
        Add(s1, base + height, s1, base, tag);
    }

    /// Casts beams from (0, sensor_z) at elevation angles from lo to hi [deg] (0: horizontal,
    /// -90: straight down) every step [deg]. Returns hits within max_range.
    std::vector<Beam> Cast(double sensor_z, double lo_deg, double hi_deg, double step_deg,
                           double max_range = 40.0, std::uint32_t seed = 1) const {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<Beam> out;
        const int count = static_cast<int>(std::lround((hi_deg - lo_deg) / step_deg)) + 1;
        for (int k = 0; k < count; ++k) {
            const double a = (lo_deg + k * step_deg) * 3.14159265358979323846 / 180.0;
            const double ds = std::cos(a);
            const double dz = std::sin(a);
            // Collect hits along the ray, nearest first.
            std::vector<std::pair<double, const Segment*>> hits;
            for (const Segment& g : segments_) {
                double t = 0.0;
                if (Intersect(0.0, sensor_z, ds, dz, g, &t) && t <= max_range) {
                    hits.push_back({t, &g});
                }
            }
            std::sort(hits.begin(), hits.end(),
                      [](const auto& x, const auto& y) { return x.first < y.first; });
            double t_hit = std::numeric_limits<double>::infinity();
            int tag = -1;
            for (const auto& [t, g] : hits) {
                if (g->stop_probability >= 1.0 || u(rng) < g->stop_probability) {
                    t_hit = t;
                    tag = g->tag;
                    break;
                }
            }
            for (const Segment& v : volumes_) {  // s0, z0, s1, z1, density, tag
                double t0 = 0.0;
                double t1 = t_hit;
                if (!Clip(0.0, ds, v.s0, v.s1, &t0, &t1) ||
                    !Clip(sensor_z, dz, v.z0, v.z1, &t0, &t1)) {
                    continue;
                }
                const double stop = t0 - std::log(1.0 - u(rng)) / v.stop_probability;
                if (stop < t1) {
                    t_hit = stop;
                    tag = v.tag;
                }
            }
            if (tag >= 0) out.push_back({t_hit * ds, sensor_z + t_hit * dz, tag});
        }
        return out;
    }

    /// A permeable axis-aligned volume (grass, a bush) over [s0, s1] x [z0, z1]: a beam that
    /// enters it stops after an exponentially distributed path of mean 1 / density [m]
    /// (Beer-Lambert), unless it leaves the volume first.
    void Volume(double s0, double s1, double z0, double z1, double density, int tag) {
        volumes_.push_back({s0, z0, s1, z1, density, tag});
    }

private:
    // Clips the ray parameter interval [t0, t1] to lo <= p + t d <= hi; false when empty.
    static bool Clip(double p, double d, double lo, double hi, double* t0, double* t1) {
        if (std::abs(d) < 1e-12) return p >= lo && p <= hi && *t0 < *t1;
        double a = (lo - p) / d;
        double b = (hi - p) / d;
        if (a > b) std::swap(a, b);
        *t0 = std::max(*t0, a);
        *t1 = std::min(*t1, b);
        return *t0 < *t1;
    }
    static bool Intersect(double ps, double pz, double ds, double dz, const Segment& g, double* t) {
        const double es = g.s1 - g.s0;
        const double ez = g.z1 - g.z0;
        const double den = ds * ez - dz * es;
        if (std::abs(den) < 1e-12) return false;
        const double qs = g.s0 - ps;
        const double qz = g.z0 - pz;
        const double tt = (qs * ez - qz * es) / den;
        const double u = (qs * dz - qz * ds) / den;
        if (tt <= 1e-9 || u < 0.0 || u > 1.0) return false;
        *t = tt;
        return true;
    }
    std::vector<Segment> segments_;
    std::vector<Segment> volumes_;  // s0, z0, s1, z1; stop_probability holds the density [1/m]
};

/// Converts beams of a column pointing along +x from a sensor at (sx, 0, sz) into xyz points
/// of the gravity-aligned vehicle frame, row-major (N, 3).
inline std::vector<double> ToXyz(const std::vector<Beam>& beams, double sx, double yaw = 0.0) {
    std::vector<double> xyz;
    xyz.reserve(beams.size() * 3);
    for (const Beam& b : beams) {
        xyz.push_back(sx + b.s * std::cos(yaw));
        xyz.push_back(b.s * std::sin(yaw));
        xyz.push_back(b.z);
    }
    return xyz;
}

}  // namespace undergrowth::testing
