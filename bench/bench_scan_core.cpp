// C++ benchmark of the scan analysis alone (no Python): ms per frame, ns per point.
// Usage: bench_scan_core [SCAN.bin|- [SENSOR_HEIGHT [REPEAT]]]  (KITTI float32 x y z i; -
// synthetic) Without a file, a synthetic organised 64 x 2048 frame (131,072 returns) is used.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "bench_frames.hpp"
#include "undergrowth/scan/scan_analyzer.hpp"

int main(int argc, char** argv) {
    namespace ug = undergrowth;
    ug::bench::Frame frame;
    if (!ug::bench::Read(argc, argv, /*to_ground=*/true, 50, &frame)) return 1;
    const double height = frame.height;
    const int repeat = frame.count;
    const std::vector<double>& xyz = frame.xyz;
    const std::vector<std::int32_t>& column = frame.column;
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
