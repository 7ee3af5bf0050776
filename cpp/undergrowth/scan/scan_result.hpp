// Per-point and per-column outputs of the scan analysis (DESIGN.md, `res.*`).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "undergrowth/core/types.hpp"

namespace undergrowth::scan {

/// One roughness window (paper Sec. V-C): a regression line over ground representatives that
/// span one vehicle length, and the variance of the column's GROUND points about it.
struct RoughnessWindow {
    std::int32_t column = 0;  ///< column id the window belongs to.
    float s_begin = 0.0F;     ///< [m] start of the window along the column.
    float s_end = 0.0F;       ///< [m] end of the window.
    float slope = 0.0F;       ///< [rad] inclination of the regression line (positive: rising).
    float variance = 0.0F;    ///< [m^2] variance of the ground points about the line.
};

/// Result of analysing one scan or one cloud. Per-point vectors are aligned with the input.
struct ScanResult {
    std::vector<std::uint8_t> label;     ///< PointClass per point.
    std::vector<std::uint8_t> obstacle;  ///< Obstacle per point.
    std::vector<std::uint8_t> critical;  ///< 1 where IsCritical(obstacle).
    std::vector<float> rating;           ///< severity 0..1 per point.
    std::vector<std::int32_t> cluster;   ///< cluster id per point, -1 where none.
    std::vector<float> ground_distance;  ///< [m] height over the surface, NaN where unknown.
    std::vector<std::int32_t> column;    ///< column id used per point, -1 where discarded.
    std::vector<float> local_slope;      ///< [rad] surface inclination at GROUND points, else NaN.
    std::vector<float> local_roughness;  ///< [m^2] roughness at GROUND points, else NaN.

    std::vector<PlanePoint> ground;           ///< gr_0 and the representatives, per column.
    std::vector<std::int32_t> ground_column;  ///< column id of each ground node.
    std::vector<std::int32_t> ground_index;   ///< input index of each node, -1 for gr_0.
    std::vector<RoughnessWindow> roughness;   ///< roughness windows of all columns.

    /// Sizes the per-point vectors for n points with "nothing known" values and clears the rest.
    void Reset(std::size_t n);
    std::size_t size() const { return label.size(); }
};

}  // namespace undergrowth::scan
