// Range-adaptive DBSCAN over the above-ground points of one column (paper Sec. V-D).
#pragma once

#include "undergrowth/scan/column_data.hpp"

namespace undergrowth::scan {

/// Radius of point i: with r its range from the sensor,
///   eps = max(cluster.eps_min + cluster.eps_per_metre * r, cluster.eps_beams * r * spacing).
Radius RadiusOf(const ColumnData& col, std::size_t i, const AnalysisParams& a);

/// True if q lies within the neighbourhood (radius e) of c: the one test of DBSCAN's
/// neighbours and of a cluster's ground contact.
inline bool InNeighbourhood(const PlanePoint& c, const Radius& e, const PlanePoint& q) {
    const float ds = (q.s - c.s) / e.s;
    const float dz = (q.z - c.z) / e.eps;
    return ds * ds + dz * dz <= 1.0F;
}

/// DBSCAN (minPts = cluster.min_points) over the NEAR, FAR and SKY points of the column, with
/// point i's neighbours those within its radius, computed with union-find: core points join
/// their neighbours, a border point joins the first core point that reaches it. Then returns of
/// neighbouring beams on a level surface are linked even when farther apart along s, up to 1.2
/// bare-ground beam gaps (at most 3 eps): a rock's top seen at a grazing angle is sampled that
/// sparsely. Writes col->cluster
/// (-1 for noise and for points not clustered) and col->radius; returns the number of clusters.
int RangeDbscan(ColumnData* col, const AnalysisParams& a);

/// How RangeDbscan finds the neighbours. kAuto links cells of points at once when
/// cluster.min_points <= 2 (the default); kPairwise scans every point's neighbourhood, the
/// reference the cell linking is tested against. Both give the same clusters.
enum class DbscanMethod { kAuto, kPairwise };
int RangeDbscan(ColumnData* col, const AnalysisParams& a, DbscanMethod method);

}  // namespace undergrowth::scan
