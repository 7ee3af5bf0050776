// Cost-to-come wavefront over a grid, for the navigation layer's route planner.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

namespace undergrowth::plan {

/// Relaxes `d` (row-major, rows x cols) to the fixed point of
///   d[u] = min(d[u], d[v] + step(u, v) * cost[u])  over the 8 neighbours v of u,
/// step 1 for the four edge neighbours and sqrt(2) for the diagonal ones: the cost to come
/// from the cells whose initial d is finite (each starting at its own d), where entering u
/// costs cost[u] per cell step. Cells with infinite cost are never entered. Dijkstra's
/// algorithm, multi-source: the result is exactly what sweeping the equation over the grid
/// until nothing changes gives (floating-point addition is monotone, so both find the least
/// left-to-right sum over all paths), in O(N log N) instead of O(N) per sweep times the
/// grid's diameter.
///
/// With a finite `limit` the wavefront stops once it reaches that cost: every cell whose
/// result is below limit gets exactly that result, every other cell a value of at least limit
/// (what min(result, limit) needs, as for a distance capped at a band's width).
///
/// Returns an empty string, or what is wrong with the input (a cost that is negative or NaN,
/// a d that is NaN or -inf, a NaN limit), in which case d is left unchanged.
std::string RelaxWavefront(double* d, const double* cost, std::size_t rows, std::size_t cols,
                           double limit = HUGE_VAL);

}  // namespace undergrowth::plan
