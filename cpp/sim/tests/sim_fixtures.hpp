// Small worlds with known answers, made in code, shared by the simulator's tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "sim/heightfield.hpp"
#include "sim/world.hpp"
#include "undergrowth/core/types.hpp"

namespace undergrowth::sim::testing {

enum Material : std::uint8_t { kSoil = 0, kRock = 1, kGrass = 2, kWood = 3, kWater = 4 };

/// Terrain of nx by ny nodes from (x0, y0) with heights height(x, y) [m], no grass.
inline TerrainData MakeTerrain(double x0, double y0, double res, int nx, int ny,
                               const std::function<double(double, double)>& height) {
    TerrainData d;
    d.x0 = x0;
    d.y0 = y0;
    d.resolution = res;
    d.nx = nx;
    d.ny = ny;
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            d.height.push_back(static_cast<float>(height(x0 + i * res, y0 + j * res)));
        }
    }
    const auto cells = static_cast<std::size_t>(nx - 1) * (ny - 1);
    d.truth.assign(cells, 0);
    d.veg_height.assign(cells, 0.0F);
    d.veg_density.assign(cells, 0.0F);
    d.veg_material.assign(cells, kGrass);
    return d;
}

/// Flat ground at z = 0 over [-50, 50]^2 m, 0.5 m nodes.
inline TerrainData FlatTerrain() {
    return MakeTerrain(-50.0, -50.0, 0.5, 201, 201, [](double, double) { return 0.0; });
}

/// Covers the whole terrain with a grass layer of height h [m] and density [1/m].
inline TerrainData WithGrass(TerrainData d, float h, float density) {
    d.veg_height.assign(d.veg_height.size(), h);
    d.veg_density.assign(d.veg_density.size(), density);
    return d;
}

inline Appearance Solid(std::uint8_t material, Obstacle truth) {
    Appearance a;
    a.material = material;
    a.truth_low = a.truth_high = static_cast<std::uint8_t>(truth);
    return a;
}

inline Appearance Permeable(std::uint8_t material, float density, Obstacle truth) {
    Appearance a = Solid(material, truth);
    a.density = density;
    return a;
}

/// A world of the terrain and objects; water returns 30 % of beams, all else every beam.
inline World MakeWorld(TerrainData terrain, std::vector<Primitive> shapes = {},
                       std::vector<Appearance> looks = {}) {
    return World(Heightfield(std::move(terrain)), std::move(shapes), std::move(looks),
                 {1.0F, 1.0F, 1.0F, 1.0F, 0.3F}, kSoil);
}

/// Three standard deviations of a binomial share p over n trials.
inline double ThreeSigma(double p, int n) { return 3.0 * std::sqrt(p * (1.0 - p) / n); }

}  // namespace undergrowth::sim::testing
