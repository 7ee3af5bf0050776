#include "undergrowth/scan/scan_result.hpp"

#include <limits>

namespace undergrowth::scan {

void ScanResult::Reset(std::size_t n) {
    label.assign(n, static_cast<std::uint8_t>(PointClass::kUnknown));
    obstacle.assign(n, static_cast<std::uint8_t>(Obstacle::kNone));
    critical.assign(n, 0);
    rating.assign(n, 0.0F);
    cluster.assign(n, -1);
    ground_distance.assign(n, std::numeric_limits<float>::quiet_NaN());
    column.assign(n, -1);
    local_slope.assign(n, std::numeric_limits<float>::quiet_NaN());
    local_roughness.assign(n, std::numeric_limits<float>::quiet_NaN());
    ground.clear();
    ground_column.clear();
    ground_index.clear();
    roughness.clear();
}

}  // namespace undergrowth::scan
