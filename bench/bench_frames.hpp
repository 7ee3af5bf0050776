// The frames the C++ benchmarks run on (bench_scan_core, bench_pipeline_core).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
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

/// A benchmark's frame from its command line `[SCAN.bin|- [SENSOR_HEIGHT [COUNT]]]`: the
/// KITTI scan, or (without one, or "-") the synthetic frame with its columns.
struct Frame {
    std::vector<double> xyz;
    std::vector<std::int32_t> column;  ///< the synthetic frame's columns; empty for KITTI
    double height = 1.73;              ///< [m] sensor height
    int count = 0;                     ///< the third argument, or the default
};

/// Reads the command line; z is shifted by the sensor height when `to_ground` (points over
/// the ground) and left in the sensor frame otherwise. False (with a message) if unreadable.
inline bool Read(int argc, char** argv, bool to_ground, int default_count, Frame* f) {
    f->height = argc > 2 ? std::atof(argv[2]) : 1.73;
    f->count = argc > 3 ? std::atoi(argv[3]) : default_count;
    const double dz = to_ground ? f->height : 0.0;
    const bool synthetic = argc < 2 || std::string(argv[1]) == "-";
    f->xyz = synthetic ? Synthetic(f->height, dz, &f->column) : LoadKitti(argv[1], dz);
    if (f->xyz.empty()) std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return !f->xyz.empty();
}

}  // namespace undergrowth::bench
