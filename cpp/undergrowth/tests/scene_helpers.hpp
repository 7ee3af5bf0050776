// Runs the whole scan analysis on a 2D scene seen by one column of a sensor on RAVON's mount.
#pragma once

#include <cmath>
#include <vector>

#include "scan_fixtures.hpp"
#include "undergrowth/scan/scan_analyzer.hpp"

namespace undergrowth::testing {

constexpr double kMountX = 0.5;
constexpr double kMountZ = 1.4;

/// Elevation tables [deg] of one column.
inline std::vector<double> Lms291Beams() {
    std::vector<double> e;
    for (int k = 0; k <= 360; ++k) e.push_back(-90.0 + 0.5 * k);
    return e;
}
inline std::vector<double> Hdl64Beams() {
    std::vector<double> e;
    for (int k = 0; k < 32; ++k) e.push_back(2.0 - k * (10.33 / 31.0));
    for (int k = 0; k < 32; ++k) e.push_back(-8.83 - k * (15.5 / 31.0));
    return e;
}

struct Seen {
    std::vector<Beam> beams;
    scan::ScanResult result;

    /// Share of the beams of `tag` (optionally within z range) whose obstacle is `o`.
    double Share(int tag, Obstacle o, double z_lo = -1e9, double z_hi = 1e9) const {
        int hit = 0;
        int all = 0;
        for (std::size_t i = 0; i < beams.size(); ++i) {
            if (beams[i].tag != tag || beams[i].z < z_lo || beams[i].z > z_hi) continue;
            ++all;
            hit += result.obstacle[i] == static_cast<std::uint8_t>(o);
        }
        return all > 0 ? static_cast<double>(hit) / all : -1.0;
    }
    int CriticalOf(int tag) const {
        int n = 0;
        for (std::size_t i = 0; i < beams.size(); ++i) {
            n += beams[i].tag == tag && result.critical[i] != 0;
        }
        return n;
    }
};

inline Seen Look(const Scene2D& scene, const std::vector<double>& elevations,
                 std::uint32_t seed = 1, const Config& config = Config()) {
    Seen seen;
    std::mt19937 rng(seed);
    for (double e : elevations) {
        const auto one = scene.Cast(kMountZ, e, e, 1.0, 40.0, rng());
        seen.beams.insert(seen.beams.end(), one.begin(), one.end());
    }
    scan::ScanAnalyzer analyzer(config);
    const auto xyz = ToXyz(seen.beams, kMountX);
    seen.result =
        analyzer.AnalyzeScan(PointsView::Of(xyz.data(), seen.beams.size()), {kMountX, 0, kMountZ});
    return seen;
}

inline Scene2D FlatScene() {
    Scene2D s;
    s.Terrain({{-3.0, 0.0}, {60.0, 0.0}});
    return s;
}

}  // namespace undergrowth::testing
