// The terrain: a heightfield of triangulated cells with a permeable vegetation layer (grass).
#pragma once

#include <cstdint>
#include <vector>

#include "sim/geometry.hpp"

namespace undergrowth::sim {

/// The terrain rasters, world frame. Node (i, j) lies at (x0 + i res, y0 + j res); cell (i, j)
/// spans nodes i..i+1, j..j+1 and is split into two triangles along its (i, j)-(i+1, j+1)
/// diagonal, so the surface is continuous and piecewise planar. Arrays are row-major, row = y.
struct TerrainData {
    double x0 = 0.0;                         ///< [m] world x of node (0, 0).
    double y0 = 0.0;                         ///< [m] world y of node (0, 0).
    double resolution = 0.1;                 ///< [m] node spacing.
    int nx = 0;                              ///< nodes along x (cells: nx - 1).
    int ny = 0;                              ///< nodes along y (cells: ny - 1).
    std::vector<float> height;               ///< [m] per node: ground height.
    std::vector<std::uint8_t> truth;         ///< per cell: Obstacle code of the ground there.
    std::vector<float> veg_height;           ///< [m] per cell: grass layer height, 0: none.
    std::vector<float> veg_density;          ///< [1/m] per cell: Beer-Lambert density of it.
    std::vector<std::uint8_t> veg_material;  ///< per cell: material id of the layer.
};

/// A return of the terrain.
struct TerrainHit {
    double t = kInf;          ///< [m] ray parameter of the return; infinite: none.
    bool vegetation = false;  ///< The grass layer stopped the beam (else the ground did).
    int cell = -1;            ///< Cell index (j * (nx - 1) + i) of the return.
};

class Heightfield {
public:
    /// Throws std::invalid_argument when array sizes do not match nx, ny or values are bad.
    explicit Heightfield(TerrainData data);

    const TerrainData& data() const { return data_; }
    int CellsX() const { return cx_; }
    int CellsY() const { return cy_; }
    /// Cell index holding world (x, y) [m]; -1 outside the terrain.
    int CellAt(double x, double y) const;
    /// Ground height [m] at world (x, y) [m]; NaN outside the terrain.
    double Height(double x, double y) const;
    /// Highest point of ground or vegetation [m].
    double Top() const { return z_hi_; }

    /// The first return along the ray within [t0, t1] [m]: the ground surface, or the grass
    /// layer once the beam has travelled the optical depth `budget` (an Exp(1) draw) in it.
    TerrainHit March(const Ray& ray, double t0, double t1, double budget) const;

private:
    struct Medium;  // optical depth travelled so far in the grass layer
    bool MarchBlock(const Ray& ray, double t0, double t1, int bx, int by, Medium* m,
                    TerrainHit* hit) const;
    bool MarchCell(const Ray& ray, double ta, double tb, int i, int j, Medium* m,
                   TerrainHit* hit) const;
    bool MarchPiece(double ta, double tb, double fa, double fb, int cell, Medium* m,
                    TerrainHit* hit) const;
    double HeightInCell(int i, int j, double x, double y) const;

    TerrainData data_;
    int cx_ = 0, cy_ = 0;  // cells
    int bx_ = 0, by_ = 0;  // blocks of kBlock x kBlock cells
    double x1_ = 0.0, y1_ = 0.0;
    double z_lo_ = 0.0, z_hi_ = 0.0;
    std::vector<float> cell_hi_;   // [m] per cell: highest node + grass height
    std::vector<float> block_hi_;  // [m] per block: highest cell_hi_
};

}  // namespace undergrowth::sim
