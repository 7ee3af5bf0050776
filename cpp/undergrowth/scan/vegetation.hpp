// Vegetation discrimination by shadow and penetration (paper Sec. V-B, Fig. 4).
#pragma once

#include "undergrowth/scan/column_data.hpp"

namespace undergrowth::scan {

/// Judges every run of above-ground points (NEAR, FAR, SKY) between two ground-level returns.
///
/// With S the sensor, H its height over the surface, p the run point of greatest elevation
/// (the last beam the structure stopped) and g_b the next ground return, both tests compare the
/// ground the run hides with the gap that neighbouring beams leave on bare ground at that range
/// (ColumnData::BareGap, from the column's beam spacing), so they hold for the dense LMS291 and
/// for sparse multi-beam columns alike:
///  - Shadow (the paper's intercept theorem): the shadow behind the run's far end s_f, less one
///    bare-ground gap, bounds the height of what casts it: h = H (s_b' - s_f) / s_b' with
///    s_b' = s_b - gap(s_b). If h exceeds the ground clearance, every point of the run is solid
///    (kFlagSolid). Without a ground return behind the run, the shadow reaches the range limit.
///  - Penetration: a solid of p's height would hide the ground up to where p's beam would have
///    met the surface behind it (s_land; on level ground s_p H / (H - d_p)). A ground return
///    from a lower beam than p's (it ran beneath p, not over the structure's top) and nearer
///    than s_land, by more than
///    shadow_tolerance bare-ground gaps, came through the structure: the run is flexible
///    (kFlagFlexible). Otherwise its shadow is complete but short: a small solid (kFlagCompact).
void AnalyzeShadows(ColumnData* col, const AnalysisParams& a);

}  // namespace undergrowth::scan
