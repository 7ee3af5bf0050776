// Corrections of the load-bearing surface that Eq. 1 alone gets wrong, and steps (Sec. V-C).
#pragma once

#include "undergrowth/scan/column_data.hpp"

namespace undergrowth::scan {

/// Refines the column's surface and re-classifies its points:
///  1. Lower repair: a BENEATH_GROUND point that both neighbouring nodes reach within the climb
///     limit becomes a node. Eq. 1 is greedy and can pass over such a return (a penetrating
///     beam among grass tops); what stays beneath afterwards is out of reach: a hole.
///  2. Objects: Eq. 1 climbs onto the flat top of a rock or a box when the top is wider than
///     the cone's reach. A stretch of nodes raised more than vehicle.max_step above the surface
///     behind a shadow drop, and at most terrain.ledge_length long, is an object on the ground:
///     its nodes are removed (the surface bridges under it) and its points are flagged
///     kFlagOccluder, to be judged as obstacles "whatever Equation 1 chose".
void RefineSurface(ColumnData* col, const AnalysisParams& a);

/// Steps (Fig. 5b): a rise between neighbouring nodes of more than vehicle.max_step, with a
/// solid face (points above the segment, steeper than the climb limit seen from its base, not
/// penetrated by beams according to V-B) reaching more than max_step above the base. The face
/// points are flagged kFlagStep. Call after AnalyzeShadows.
void MarkSteps(ColumnData* col, const AnalysisParams& a);

}  // namespace undergrowth::scan
