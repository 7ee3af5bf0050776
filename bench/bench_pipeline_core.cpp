// C++ benchmark of the whole pipeline alone (no Python): ms per frame for each stage (scan
// analysis, map update with the voxel traversal, sector maps), driving forward at 2 m/s and
// 10 Hz so the map scrolls, as bench/bench_pipeline.py does through Python.
// Usage: bench_pipeline_core [SCAN.bin [SENSOR_HEIGHT [FRAMES]]]  (KITTI float32 x y z i)
// Without a file, a synthetic organised 64 x 2048 frame (131,072 returns) is used.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "bench_frames.hpp"
#include "undergrowth/pipeline/pipeline.hpp"

namespace {

double Median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    namespace ug = undergrowth;
    ug::bench::Frame frame;
    if (!ug::bench::Read(argc, argv, /*to_ground=*/false, 40, &frame)) return 1;
    const double height = frame.height;
    const int frames = frame.count;
    const std::vector<double>& xyz = frame.xyz;
    const std::vector<std::int32_t>& column = frame.column;
    const std::size_t n = xyz.size() / 3;
    ug::Config config;
    config.mount.x = 0.0;
    config.mount.y = 0.0;
    config.mount.z = height;
    ug::Pipeline pipe(config);
    ug::ColumnsView cols{column.data(), column.size(), 1};
    ug::scan::ScanResult out;
    std::vector<double> transform, analysis, map, sensors, total;
    for (int k = 0; k < frames + 3; ++k) {
        double pose[16] = {1, 0, 0, 0.2 * k, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        ug::StageTiming t;
        pipe.Process(ug::PointsView::Of(xyz.data(), n), pose, column.empty() ? nullptr : &cols,
                     nullptr, 0.1 * k, &out, &t);
        if (k < 3) continue;  // warm-up
        transform.push_back(t.transform);
        analysis.push_back(t.analysis);
        map.push_back(t.map);
        sensors.push_back(t.sensors);
        total.push_back(t.total);
    }
    std::printf(
        "%zu points (%s), medians of %d frames: total %.2f ms (transform %.2f, analysis %.2f, map "
        "%.2f, sensors %.2f); map %.1f MiB\n",
        n, column.empty() ? "binned by azimuth" : "columns given", frames, Median(total),
        Median(transform), Median(analysis), Median(map), Median(sensors),
        static_cast<double>(pipe.Map().Bytes()) / (1024.0 * 1024.0));
    return 0;
}
