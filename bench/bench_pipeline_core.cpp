// C++ benchmark of the whole pipeline alone (no Python): ms per frame for each stage (scan
// analysis, map update with the voxel traversal, sector maps), driving forward at 2 m/s and
// 10 Hz so the map scrolls, as bench/bench_pipeline.py does through Python.
// Usage: bench_pipeline_core [SCAN.bin [SENSOR_HEIGHT [FRAMES]]]  (KITTI float32 x y z i)
// Without a file, a synthetic organised 64 x 2048 frame (131,072 returns) is used.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "undergrowth/pipeline/pipeline.hpp"

namespace {

std::vector<double> LoadKitti(const char* path) {  // sensor frame
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return {};
    const auto bytes = static_cast<std::size_t>(in.tellg());
    std::vector<float> raw(bytes / sizeof(float));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(bytes));
    std::vector<double> xyz;
    for (std::size_t i = 0; i + 3 < raw.size(); i += 4) {
        xyz.insert(xyz.end(), {raw[i], raw[i + 1], raw[i + 2]});
    }
    return xyz;
}

// Level ground, posts every 64 columns at 6 m and a wall of trees at 15 m (bench_scan_core's).
std::vector<double> Synthetic(double height, std::vector<std::int32_t>* column) {
    std::vector<double> xyz;
    const double pi = 3.14159265358979;
    for (int c = 0; c < 2048; ++c) {
        const double az = -pi + 2.0 * pi * c / 2048;
        for (int r = 0; r < 64; ++r) {
            const double el = (-16.6 + 33.2 * r / 63.0) * pi / 180.0;
            double t = el < 0.0 ? height / -std::tan(el) : 1e9;
            if (c % 64 < 3 && t > 6.0) t = 6.0;
            if (t > 15.0) t = 15.0;
            xyz.insert(xyz.end(), {t * std::cos(az), t * std::sin(az), t * std::tan(el)});
            column->push_back(c);
        }
    }
    return xyz;
}

double Median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    namespace ug = undergrowth;
    const double height = argc > 2 ? std::atof(argv[2]) : 1.73;
    const int frames = argc > 3 ? std::atoi(argv[3]) : 40;
    std::vector<std::int32_t> column;
    const bool synthetic = argc < 2 || std::string(argv[1]) == "-";
    const std::vector<double> xyz = synthetic ? Synthetic(height, &column) : LoadKitti(argv[1]);
    if (xyz.empty()) {
        std::fprintf(stderr, "cannot read %s\n", argv[1]);
        return 1;
    }
    const std::size_t n = xyz.size() / 3;
    ug::Config config;
    config.mount.x = 0.0;
    config.mount.y = 0.0;
    config.mount.z = height;
    ug::Pipeline pipe(config);
    ug::ColumnsView cols{column.data(), column.size(), 1};
    ug::scan::ScanResult out;
    std::vector<double> analysis, map, sensors, total;
    for (int k = 0; k < frames + 3; ++k) {
        double pose[16] = {1, 0, 0, 0.2 * k, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        ug::StageTiming t;
        pipe.Process(ug::PointsView::Of(xyz.data(), n), pose, column.empty() ? nullptr : &cols,
                     nullptr, 0.1 * k, &out, &t);
        if (k < 3) continue;  // warm-up
        analysis.push_back(t.analysis);
        map.push_back(t.map);
        sensors.push_back(t.sensors);
        total.push_back(t.total);
    }
    std::printf(
        "%zu points (%s), medians of %d frames: total %.2f ms (analysis %.2f, map %.2f, sensors "
        "%.2f); map %.1f MiB\n",
        n, column.empty() ? "binned by azimuth" : "columns given", frames, Median(total),
        Median(analysis), Median(map), Median(sensors),
        static_cast<double>(pipe.Map().Bytes()) / (1024.0 * 1024.0));
    return 0;
}
