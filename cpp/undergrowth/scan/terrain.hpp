// Terrain roughness and negative obstacles of one column (paper Sec. V-C, Fig. 5a).
#pragma once

#include <cstdint>

#include "undergrowth/scan/column_data.hpp"

namespace undergrowth::scan {

/// Regression lines over overlapping windows of the surface nodes, each one vehicle length
/// long and terrain.roughness_overlap apart; the variance of the window's GROUND points about
/// its line is the roughness. Appends the windows to col->windows (tagged `column`) and stores
/// on every GROUND point the largest variance of the windows covering it.
void ComputeRoughness(ColumnData* col, const AnalysisParams& a, std::int32_t column);

/// Flags negative obstacles (kFlagNegative), three ways:
///  - a BENEATH_GROUND region (consecutive beneath returns, not interrupted by ground) longer
///    than half the wheel diameter (the paper's d_neg, 0.4 m for RAVON);
///  - ground between nodes that fall more steeply than the descent limit;
///  - a gap between neighbouring ground-level returns with nothing above ground in between,
///    longer than the bare-ground beam gap by more than d_neg, whose far side lies below the
///    surface continued from its near side (and never above the edge) and was hit by a higher
///    beam than the edge: the beams reached down into it, its floor is unseen, so it is treated
///    as a hole. The approach must have been seen without shadows, and a floor seen right
///    behind the gap, level and no deeper than vehicle.max_step, makes it a shallow dip instead.
///    Its near edge and its far wall, up to d_neg beyond the first return behind the gap, are
///    flagged.
void FindNegativeObstacles(ColumnData* col, const AnalysisParams& a);

}  // namespace undergrowth::scan
