// libFuzzer target: the per-column scan analysis (paper Sec. V) on arbitrary points, sensor
// origins, column ids and a few configuration knobs. Bad input may throw
// std::invalid_argument; anything else (a crash, a sanitizer report, a broken invariant of the
// result) is a finding.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "fuzz_input.hpp"
#include "undergrowth/scan/scan_analyzer.hpp"

using undergrowth::fuzz::Input;
using undergrowth::fuzz::Require;
namespace ug = undergrowth;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Input in(data, size);
    const auto mode = in.Take<std::uint8_t>();
    const bool raw = (mode & 0x01) != 0;        // raw float coordinates
    const bool cloud = (mode & 0x02) != 0;      // AnalyzeCloud, else AnalyzeScan
    const bool columns = (mode & 0x04) != 0;    // explicit column ids
    const bool as_double = (mode & 0x08) != 0;  // float64 points
    ug::Config config;
    if ((mode & 0x10) != 0) config.scan.azimuth_bin_deg = 0.1 + in.Take<std::uint8_t>() / 16.0;
    if ((mode & 0x20) != 0) config.vegetation.beam_spacing_deg = in.Take<std::uint8_t>() / 64.0;
    if ((mode & 0x40) != 0) config.scan.ignore_footprint = false;
    if (!ug::Validate(config).empty()) return 0;
    ug::scan::ScanAnalyzer analyzer(config);
    const ug::Vec3 sensor{in.Coordinate(raw), in.Coordinate(raw), in.Coordinate(raw)};
    std::vector<float> f32;
    std::vector<double> f64;
    std::vector<std::int32_t> ids;
    while (in.Left() > 0 && ids.size() < 20000) {
        const double x = in.Coordinate(raw), y = in.Coordinate(raw), z = in.Coordinate(raw);
        for (double v : {x, y, z}) {
            if (as_double) {
                f64.push_back(v);
            } else {
                f32.push_back(static_cast<float>(v));
            }
        }
        ids.push_back(columns ? in.Take<std::int8_t>() * 1000003 : 0);
    }
    const std::size_t n = ids.size();
    ug::PointsView view =
        as_double ? ug::PointsView::Of(f64.data(), n) : ug::PointsView::Of(f32.data(), n);
    if (n == 0) view = ug::PointsView{};
    ug::ColumnsView cols{ids.data(), n, 1};
    ug::scan::ScanResult r;
    try {
        if (cloud) {
            analyzer.AnalyzeCloud(view, sensor, columns ? &cols : nullptr, &r);
        } else {
            analyzer.AnalyzeScan(view, sensor, &r);
        }
    } catch (const std::invalid_argument&) {
        return 0;
    }
    // The contract of DESIGN.md: one value per input point, enums in range.
    Require(r.size() == n && r.obstacle.size() == n && r.rating.size() == n);
    for (std::size_t i = 0; i < n; ++i) {
        Require(r.label[i] <= static_cast<std::uint8_t>(ug::PointClass::kSky));
        Require(r.obstacle[i] <= static_cast<std::uint8_t>(ug::Obstacle::kStep));
        Require(r.critical[i] ==
                (ug::IsCritical(static_cast<ug::Obstacle>(r.obstacle[i])) ? 1 : 0));
        Require(!(r.rating[i] < 0.0F) && !(r.rating[i] > 1.0F));
    }
    Require(r.ground.size() == r.ground_column.size() && r.ground.size() == r.ground_index.size());
    for (std::int32_t g : r.ground_index) Require(g >= -1 && g < static_cast<std::int64_t>(n));
    return 0;
}
