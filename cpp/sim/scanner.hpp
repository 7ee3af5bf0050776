// Casts a sensor model's beams into a world: labelled returns in the sensor frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/geometry.hpp"
#include "sim/sensor_model.hpp"
#include "sim/world.hpp"

namespace undergrowth::sim {

/// Returns of one or more scans, one entry per return (misses are not stored).
struct ScanPoints {
    std::vector<float> xyz;              ///< [m] 3 per return: the mount frame (pan applied).
    std::vector<float> range;            ///< [m] measured range (with noise).
    std::vector<double> time;            ///< [s] time of the return's column.
    std::vector<float> pan;              ///< [rad] pan angle of the column.
    std::vector<std::int32_t> column;    ///< azimuth column (plus the caller's base).
    std::vector<std::int32_t> ring;      ///< beam index, 0 the top beam.
    std::vector<std::int32_t> source;    ///< object index, or Source (ground, grass layer).
    std::vector<std::uint8_t> material;  ///< material id of the true hit.
    std::vector<std::uint8_t> truth;     ///< Obstacle code of the true hit.

    std::size_t size() const { return range.size(); }
    void Reserve(std::size_t n);
};

/// One frame of a spinning sensor, or one vertical scan of a line scanner, at time t [s].
/// world_T_mount: the sensor mount's pose; a panned sensor turns about the mount's z axis by
/// model.Pan(time of the column). Random draws are keyed by (scan_key, column, ring) only.
/// Appends to *out; stored columns are column_base + the model's column index.
void CastScan(const World& world, const SensorModel& model, const Rigid& world_T_mount, double t,
              std::uint64_t scan_key, std::int32_t column_base, ScanPoints* out);

}  // namespace undergrowth::sim
