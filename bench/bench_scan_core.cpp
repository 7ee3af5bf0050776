// C++ benchmark of the scan analysis alone (no Python): ms per frame, ns per point.
// Usage: bench_scan_core [SCAN.bin|- [SENSOR_HEIGHT [REPEAT]]]  (KITTI float32 x y z i; -
// synthetic) Without a file, a synthetic organised 64 x 2048 frame (131,072 returns) is used.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "undergrowth/scan/scan_analyzer.hpp"

namespace {

std::vector<double> LoadKitti(const char* path, double height) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return {};
    const auto bytes = static_cast<std::size_t>(in.tellg());
    std::vector<float> raw(bytes / sizeof(float));
    in.seekg(0);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(bytes));
    std::vector<double> xyz;
    for (std::size_t i = 0; i + 3 < raw.size(); i += 4) {
        xyz.insert(xyz.end(), {raw[i], raw[i + 1], raw[i + 2] + height});
    }
    return xyz;
}

std::vector<double> Synthetic(double height, std::vector<std::int32_t>* column) {
    std::vector<double> xyz;
    const double pi = 3.14159265358979;
    for (int c = 0; c < 2048; ++c) {
        const double az = -pi + 2.0 * pi * c / 2048;
        for (int r = 0; r < 64; ++r) {
            const double el = (-16.6 + 33.2 * r / 63.0) * pi / 180.0;
            // Level ground, posts every 64 columns at 6 m, and a wall of trees at 15 m that
            // returns the upper beams: an OS1-64 frame with every beam answered.
            double t = el < 0.0 ? height / -std::tan(el) : 1e9;
            if (c % 64 < 3 && t > 6.0) t = 6.0;
            if (t > 15.0) t = 15.0;
            const double z = height + t * std::tan(el);
            xyz.insert(xyz.end(), {t * std::cos(az), t * std::sin(az), z});
            column->push_back(c);
        }
    }
    return xyz;
}

}  // namespace

int main(int argc, char** argv) {
    namespace ug = undergrowth;
    const double height = argc > 2 ? std::atof(argv[2]) : 1.73;
    const int repeat = argc > 3 ? std::atoi(argv[3]) : 50;
    std::vector<std::int32_t> column;
    const bool synthetic = argc < 2 || std::string(argv[1]) == "-";
    std::vector<double> xyz = synthetic ? Synthetic(height, &column) : LoadKitti(argv[1], height);
    if (xyz.empty()) {
        std::fprintf(stderr, "cannot read %s\n", argv[1]);
        return 1;
    }
    const std::size_t n = xyz.size() / 3;
    ug::Config config;
    config.mount.x = 0.0;
    config.mount.z = height;
    ug::scan::ScanAnalyzer analyzer(config);
    const ug::Vec3 sensor{0.0, 0.0, height};
    ug::ColumnsView cols{column.data(), column.size(), 1};
    ug::scan::ScanResult out;
    std::vector<double> ms;
    for (int k = 0; k < repeat + 3; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        analyzer.AnalyzeCloud(ug::PointsView::Of(xyz.data(), n), sensor,
                              column.empty() ? nullptr : &cols, &out);
        const auto t1 = std::chrono::steady_clock::now();
        if (k >= 3) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    const double med = ms[ms.size() / 2];
    std::printf("%zu points (%s): median %.2f ms per frame, %.1f ns per point (min %.2f ms)\n", n,
                column.empty() ? "binned by azimuth" : "columns given", med, med * 1e6 / n,
                ms.front());
    return 0;
}
