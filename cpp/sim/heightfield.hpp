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
    static constexpr int kTile = 8;  ///< Tiles of a pyramid level per side of the next one's.

    /// Throws std::invalid_argument when array sizes do not match nx, ny or values are bad.
    explicit Heightfield(TerrainData data);

    const TerrainData& data() const { return data_; }
    int CellsX() const { return cx_; }
    int CellsY() const { return cy_; }
    /// Cell index holding world (x, y) [m]; -1 outside the terrain.
    int CellAt(double x, double y) const;
    /// Ground height [m] at world (x, y) [m]; NaN outside the terrain.
    double Height(double x, double y) const;
    /// Lowest ground height [m] over the rectangle [x0, x1] x [y0, y1] [m]; -inf where it
    /// reaches outside the terrain.
    double MinHeight(double x0, double y0, double x1, double y1) const;
    /// Highest point of ground or vegetation [m].
    double Top() const { return z_hi_; }

    /// The first return along the ray within [t0, t1] [m]: the ground surface, or the grass
    /// layer once the beam has travelled the optical depth `budget` (an Exp(1) draw) in it.
    TerrainHit March(const Ray& ray, double t0, double t1, double budget) const;

private:
    struct Medium;  // the ray being marched and what it has met in the grass layer
    /// A level of the max pyramid: level 0 are the cells, each next level's tiles hold
    /// kTile x kTile tiles of the one below.
    struct Level {
        int nx = 0, ny = 0;
        double size = 0.0;      // [m] tile side
        double inv_size = 0.0;  // [1/m]
        std::vector<float> hi;  // [m] highest ground + grass in the tile
    };
    bool MarchLevel(double t0, double t1, int level, int lo_x, int hi_x, int lo_y, int hi_y,
                    Medium* m, TerrainHit* hit) const;
    bool MarchCells(double t0, double t1, int lo_x, int hi_x, int lo_y, int hi_y, Medium* m,
                    TerrainHit* hit) const;
    double HeightInCell(int i, int j, double x, double y) const;
    Level Coarser() const;

    TerrainData data_;
    int cx_ = 0, cy_ = 0;  // cells
    double x1_ = 0.0, y1_ = 0.0;
    double inv_res_ = 10.0;  // [1/m]
    double z_lo_ = 0.0, z_hi_ = 0.0;
    std::vector<Level> levels_;  // levels_[0].hi: per cell, highest node + grass height
};

}  // namespace undergrowth::sim
