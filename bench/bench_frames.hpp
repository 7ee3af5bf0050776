// The frames the C++ benchmarks run on (bench_scan_core, bench_pipeline_core).
#pragma once

#include <cmath>
#include <cstdint>
#include <fstream>
#include <vector>

namespace undergrowth::bench {

/// A KITTI scan (float32 x y z intensity), z shifted by `dz` [m]; empty if unreadable.
inline std::vector<double> LoadKitti(const char* path, double dz) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return {};
    const auto bytes = static_cast<std::size_t>(in.tellg());
    std::vector<float> raw(bytes / sizeof(float));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(bytes));
    std::vector<double> xyz;
    for (std::size_t i = 0; i + 3 < raw.size(); i += 4) {
        xyz.insert(xyz.end(), {raw[i], raw[i + 1], raw[i + 2] + dz});
    }
    return xyz;
}

/// A synthetic organised 64 x 2048 frame (131,072 returns) from a sensor `height` [m] over
/// level ground, z shifted by `dz` [m]: posts every 64 columns at 6 m, and a wall of trees at
/// 15 m that returns the upper beams (an OS1-64 frame with every beam answered).
inline std::vector<double> Synthetic(double height, double dz, std::vector<std::int32_t>* column) {
    std::vector<double> xyz;
    const double pi = 3.14159265358979;
    for (int c = 0; c < 2048; ++c) {
        const double az = -pi + 2.0 * pi * c / 2048;
        for (int r = 0; r < 64; ++r) {
            const double el = (-16.6 + 33.2 * r / 63.0) * pi / 180.0;
            double t = el < 0.0 ? height / -std::tan(el) : 1e9;
            if (c % 64 < 3 && t > 6.0) t = 6.0;
            if (t > 15.0) t = 15.0;
            xyz.insert(xyz.end(), {t * std::cos(az), t * std::sin(az), dz + t * std::tan(el)});
            column->push_back(c);
        }
    }
    return xyz;
}

}  // namespace undergrowth::bench
