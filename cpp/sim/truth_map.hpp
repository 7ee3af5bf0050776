// Ground truth on a world-aligned grid, for scoring maps: the worst obstacle class in each
// cell and the true ground height under the vegetation.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/world.hpp"

namespace undergrowth::sim {

/// Rasters of nx by ny cells, row-major with row = y and column = x (the project's grid map
/// convention); cell (i, j) spans x0 + [i, i + 1) res, y0 + [j, j + 1) res [m].
struct TruthRaster {
    double x0 = 0.0;          ///< [m] world x of the corner of cell (0, 0).
    double y0 = 0.0;          ///< [m] world y of the corner of cell (0, 0).
    double resolution = 0.2;  ///< [m] cell side.
    int nx = 0;
    int ny = 0;
    std::vector<std::uint8_t> obstacle;  ///< Worst Obstacle code met in the cell (Severity).
    std::vector<float> ground;           ///< [m] ground height at the cell centre; NaN off terrain.
    std::vector<float> vegetation;       ///< [m] top of vegetation standing on the ground, over it.
    std::vector<float> surface;          ///< [m] top of the ground or of solids standing on it.
};

/// Rank of an Obstacle code for "worst in the cell": NONE < HARMLESS_OVERHANG < VEGETATION <
/// TACTILE < STEP < NEGATIVE < OVERHANGING < INSURMOUNTABLE (critical classes rank highest).
int Severity(std::uint8_t obstacle);

/// Samples each cell at samples x samples points: the terrain's truth raster, the grass layer
/// (VEGETATION) and every object over the point, whose class is its truth_low or truth_high
/// by the height of its underside over the ground (canopies and branches above the robot are
/// HARMLESS_OVERHANG). Shapes thinner than the sample spacing are widened to it, so a thin
/// trunk or branch always marks the cell it stands in. Objects buried under the ground count
/// for nothing.
TruthRaster RasterizeTruth(const World& world, double x0, double y0, double resolution, int nx,
                           int ny, int samples);

}  // namespace undergrowth::sim
