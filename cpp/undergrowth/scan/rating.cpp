#include <algorithm>
#include <cmath>

#include "undergrowth/scan/clustering.hpp"

namespace undergrowth::scan {

void RatePoints(ColumnData* col, const AnalysisParams& a, int clusters) {
    const std::size_t n = col->size();
    // Cluster tops, so every point of one object carries the same rating.
    std::vector<float>& top = col->scratch;
    top.assign(static_cast<std::size_t>(clusters), 0.0F);
    for (std::size_t i = 0; i < n; ++i) {
        const std::int32_t c = col->cluster[i];
        if (c >= 0 && std::isfinite(col->height[i])) {
            float& t = top[static_cast<std::size_t>(c)];
            t = std::max(t, col->height[i]);
        }
    }
    // Slopes only at GROUND points: no other is rated by it or reports it (local_slope).
    col->slope.resize(n);
    col->profile.SlopesAlong(col->p.data(), n, col->slope.data(), col->cls.data());
    for (std::size_t i = 0; i < n; ++i) {
        const Obstacle o = col->obstacle[i];
        float r = 0.0F;
        if (IsCritical(o)) {
            r = 1.0F;
        } else if (o == Obstacle::kVegetation || o == Obstacle::kTactile) {
            const std::int32_t c = col->cluster[i];
            const float h = c >= 0 ? top[static_cast<std::size_t>(c)] : col->height[i];
            const float rel = std::min(1.0F, std::max(0.0F, h / a.vehicle_height));
            r = o == Obstacle::kVegetation ? 0.10F + 0.35F * rel : 0.50F + 0.45F * rel;
        } else if (o == Obstacle::kNone && col->cls[i] == PointClass::kGround) {
            const float rough = std::sqrt(col->roughness[i]) / a.roughness_ref;
            const float slope = std::abs(col->slope[i]) / a.tan_climb;
            r = 0.49F * std::min(1.0F, std::max(rough, slope));
        }
        col->rating[i] = r;
    }
}

}  // namespace undergrowth::scan
