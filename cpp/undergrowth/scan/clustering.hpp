// Range-adaptive DBSCAN with the paper's compatibility rules, and the severity rating
// (paper Sec. V-D, VIII-A).
#pragma once

#include "undergrowth/scan/column_data.hpp"

namespace undergrowth::scan {

/// Clusters the column's above-ground points (NEAR, FAR, SKY) with DBSCAN in the (s, z) plane.
/// The radius of point p grows with its range r from the sensor, as the laser's samples spread:
///   eps(p) = max(cluster.eps_min + cluster.eps_per_metre * r, cluster.eps_beams * r * spacing),
/// and along s it stretches to 1.2 times the gap neighbouring beams leave on a level surface at
/// p's height (at most 3 eps): the top of a rock seen at a grazing angle is sampled that sparsely.
/// Mixed clusters are allowed; each cluster is then judged by its contacts:
///   - FAR points close to ground (a NEAR point, or a GROUND return within eps) and to sky (a
///     SKY point, or a FAR point in the column's top beam: the structure fills the sensor's
///     field of view, as a trunk does for an HDL-64): INSURMOUNTABLE, e.g. a tree;
///   - FAR points without ground contact (standalone or touching only sky), all higher than
///     vehicle.bumper_top: OVERHANGING (the bumper would pass beneath: no tactile test);
///     resting on other above-ground returns (grass tops over grass) counts as ground contact;
///   - ground contact only (or NEAR points only): VEGETATION when at least
///     vegetation.flexible_share of its points showed penetration (V-B) and, for objects that
///     span 4 beams or more, at least vegetation.permeability_min of the beams aimed across
///     its elevation span passed it to the ground beyond; else TACTILE. Points whose own shadow
///     proved them solid stay TACTILE either way;
///   - SKY points: HARMLESS_OVERHANG (the robot passes beneath).
/// Flags of V-C override: NEGATIVE on ground-level points, STEP on step faces. Negative regions
/// get cluster ids of their own. Cluster ids are local to the column, from 0; returns the count.
int ClusterAndJudge(ColumnData* col, const AnalysisParams& a);

/// Severity rating per point, in [0, 1]:
///   ground:      0.49 * min(1, max(sqrt(roughness) / rating.roughness_ref, |slope| / tan(climb)))
///   VEGETATION:  0.10 + 0.35 * min(1, h / vehicle.height)
///   TACTILE:     0.50 + 0.45 * min(1, h / vehicle.height)
///   critical:    1 (INSURMOUNTABLE, OVERHANGING, NEGATIVE, STEP)
///   otherwise:   0 (sky, harmless overhangs, unknown, noise)
/// h is the height over ground of the point's cluster (its highest point), so every point of
/// one object carries the same rating. Below 0.5 the robot drives slowly; from 0.5 it may only
/// creep and test with the bumper. `clusters`: the column's number of cluster ids, as
/// ClusterAndJudge returned it.
void RatePoints(ColumnData* col, const AnalysisParams& a, int clusters);

}  // namespace undergrowth::scan
