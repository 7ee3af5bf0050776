// libFuzzer target: the short-term memory (paper Sec. VI) and the virtual sensors (Sec. VII).
// The input is a little program of operations on one GridMap and one Pipeline: recentre,
// insert an analysed frame (arbitrary points, labels, heights, sensor, stamp), process a raw
// frame with an arbitrary pose, read every layer and the sector maps. Bad input may throw
// std::invalid_argument; a crash, a sanitizer report or an inf in a layer is a finding.
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "undergrowth/memory/layers.hpp"
#include "undergrowth/pipeline/pipeline.hpp"
#include "undergrowth/sensors/sector_map.hpp"

using undergrowth::fuzz::Input;
using undergrowth::fuzz::Require;
namespace ug = undergrowth;

namespace {

void Insert(Input& in, bool raw, ug::memory::GridMap* map) {
    const std::size_t n = in.Take<std::uint8_t>();
    std::vector<float> xyz, height, slope, rough;
    std::vector<std::uint8_t> label, obstacle;
    std::vector<std::int32_t> cluster;
    for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(in.Coordinate(raw, 200.0)));
        label.push_back(in.Take<std::uint8_t>() % 7);     // 6: invalid, must throw
        obstacle.push_back(in.Take<std::uint8_t>() % 9);  // 8: invalid, must throw
        cluster.push_back(in.Take<std::int8_t>());
        height.push_back(static_cast<float>(in.Coordinate(raw)));
        slope.push_back(static_cast<float>(in.Coordinate(raw)));
        rough.push_back(static_cast<float>(in.Coordinate(raw)));
    }
    ug::memory::MapFrame f;
    f.xyz = xyz.data();
    f.n = n;
    f.label = label.data();
    f.obstacle = obstacle.data();
    f.cluster = cluster.data();
    f.height = height.data();
    f.slope = slope.data();
    f.roughness = rough.data();
    f.sensor = {in.Coordinate(raw, 200.0), in.Coordinate(raw, 200.0), in.Coordinate(raw)};
    f.stamp = in.Coordinate(raw);
    map->Insert(f);
}

void Process(Input& in, bool raw, ug::Pipeline* pipe) {
    std::array<double, 16> pose{};
    const bool rigid = (in.Take<std::uint8_t>() & 1) != 0;
    if (rigid) {
        const ug::Pose p = ug::Pose::FromXyzRpy(
            in.Coordinate(raw, 100.0), in.Coordinate(raw, 100.0), in.Coordinate(raw),
            in.Coordinate(false), in.Coordinate(false), in.Coordinate(false, 100.0));
        pose = p.Matrix();
    } else {
        for (double& v : pose) v = in.Coordinate(raw);
    }
    const std::size_t n = in.Take<std::uint8_t>() * 4U;
    std::vector<float> pts;
    for (std::size_t i = 0; i < 3 * n; ++i) pts.push_back(static_cast<float>(in.Coordinate(raw)));
    ug::scan::ScanResult out;
    pipe->Process(ug::PointsView::Of(pts.data(), n), pose.data(), nullptr, nullptr,
                  in.Coordinate(raw), &out, nullptr);
    Require(out.size() == n);
}

// Reads one layer (`which` < the number of layers) or all of them, the occupancy grid and the
// sector maps; no layer may hold an infinity, no sector a NaN distance.
void ReadAll(const ug::memory::GridMap& map, const ug::Pipeline& pipe, std::size_t which) {
    const auto cells = static_cast<std::size_t>(map.Size()) * map.Size();
    std::vector<float> layer(cells);
    const auto& names = ug::memory::LayerNames();
    for (std::size_t k = 0; k < names.size(); ++k) {
        if (which < names.size() && k != which) continue;
        ug::memory::Layer(map, names[k], layer.data());
        for (float v : layer) Require(!std::isinf(v));
    }
    std::vector<std::int8_t> occ(cells);
    ug::memory::Occupancy(map, occ.data());
    for (const auto& s : pipe.Sensors()) {
        for (float d : s.distance) Require(!std::isnan(d) && d >= 0.0F);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Input in(data, size);
    const auto flags = in.Take<std::uint8_t>();
    const bool raw = (flags & 1) != 0;
    ug::Config config;
    config.map.size = 10.0;  // small map (50 x 50 fields): the fuzzer scrolls and wraps it often
    config.map.trace_every = 1 + (flags >> 4);
    ug::memory::GridMap map(config);
    ug::Pipeline pipe(config);
    for (int op = 0; op < 16 && in.Left() > 0; ++op) {
        try {
            switch (in.Take<std::uint8_t>() % 5) {
                case 0:
                    map.Recentre(in.Coordinate(raw, 50.0), in.Coordinate(raw, 50.0));
                    break;
                case 1:
                    Insert(in, raw, &map);
                    break;
                case 2:
                    Process(in, raw, &pipe);
                    break;
                case 3:
                    map.Clear();
                    break;
                default: {
                    const std::size_t which = in.Take<std::uint8_t>();
                    ReadAll(map, pipe, which);
                    ReadAll(pipe.Map(), pipe, which);
                }
            }
        } catch (const std::invalid_argument&) {
            // bad input, named: fine
        }
    }
    ReadAll(map, pipe, SIZE_MAX);
    ReadAll(pipe.Map(), pipe, SIZE_MAX);
    return 0;
}
