#include "sim/truth_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "undergrowth/core/types.hpp"

namespace undergrowth::sim {
namespace {

constexpr double kContact = 0.1;  // [m] an underside this close to the ground stands on it
constexpr double kAbove = 1.0e4;  // [m] start of the vertical probe rays

struct CellTruth {
    std::uint8_t obstacle = 0;
    float vegetation = 0.0F;
    float surface = -static_cast<float>(kInf);

    void Raise(std::uint8_t o) {
        if (Severity(o) > Severity(obstacle)) obstacle = o;
    }
};

// Adds what stands at world (x, y) over ground height g to the cell's truth.
void ProbePoint(const World& world, double x, double y, double g, double min_radius,
                CellTruth* cell) {
    const Heightfield& terrain = world.terrain();
    const int tc = terrain.CellAt(x, y);
    cell->Raise(terrain.data().truth[tc]);
    cell->surface = std::max(cell->surface, static_cast<float>(g));
    const float grass = terrain.data().veg_height[tc];
    if (grass > 0.0F && terrain.data().veg_density[tc] > 0.0F) {
        cell->Raise(static_cast<std::uint8_t>(Obstacle::kVegetation));
        cell->vegetation = std::max(cell->vegetation, grass);
    }
    const auto [items, n] = world.grid().At(x, y);
    const Ray down{{x, y, kAbove}, {0.0, 0.0, -1.0}};
    for (std::size_t i = 0; i < n; ++i) {
        Primitive shape = world.shapes()[items[i]];
        if (shape.shape == Shape::kCylinder) shape.radius = std::max(shape.radius, min_radius);
        const Interval in = Intersect(shape, down);
        if (in.Empty()) continue;
        const double top = kAbove - in.enter;
        const double underside = kAbove - in.exit - g;  // over the ground
        if (top < g) continue;                          // buried
        const Appearance& look = world.looks()[items[i]];
        const std::uint8_t o = underside >= look.split_height ? look.truth_high : look.truth_low;
        cell->Raise(o);
        if (underside > kContact) continue;
        if (look.density > 0.0F && o == static_cast<std::uint8_t>(Obstacle::kVegetation)) {
            cell->vegetation = std::max(cell->vegetation, static_cast<float>(top - g));
        } else if (look.density == 0.0F) {
            cell->surface = std::max(cell->surface, static_cast<float>(top));
        }
    }
}

}  // namespace

int Severity(std::uint8_t obstacle) {
    // Indexed by Obstacle code: NONE, VEGETATION, TACTILE, INSURMOUNTABLE, OVERHANGING,
    // HARMLESS_OVERHANG, NEGATIVE, STEP.
    static constexpr int kRank[] = {0, 2, 3, 7, 6, 1, 5, 4};
    return obstacle < 8 ? kRank[obstacle] : 0;
}

TruthRaster RasterizeTruth(const World& world, double x0, double y0, double resolution, int nx,
                           int ny, int samples) {
    if (!(resolution > 0.0) || nx < 1 || ny < 1 || samples < 1) {
        throw std::invalid_argument("truth map: resolution > 0, nx, ny, samples >= 1 needed");
    }
    TruthRaster r;
    r.x0 = x0;
    r.y0 = y0;
    r.resolution = resolution;
    r.nx = nx;
    r.ny = ny;
    const auto cells = static_cast<std::size_t>(nx) * ny;
    r.obstacle.assign(cells, 0);
    r.ground.assign(cells, std::nanf(""));
    r.vegetation.assign(cells, 0.0F);
    r.surface.assign(cells, std::nanf(""));
    const double step = resolution / samples;
    const double min_radius = step / std::sqrt(2.0);
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            const auto c = static_cast<std::size_t>(j) * nx + i;
            const double cx = x0 + (i + 0.5) * resolution;
            const double cy = y0 + (j + 0.5) * resolution;
            r.ground[c] = static_cast<float>(world.terrain().Height(cx, cy));
            CellTruth cell;
            for (int b = 0; b < samples; ++b) {
                for (int a = 0; a < samples; ++a) {
                    const double x = x0 + i * resolution + (a + 0.5) * step;
                    const double y = y0 + j * resolution + (b + 0.5) * step;
                    const double g = world.terrain().Height(x, y);
                    if (std::isnan(g)) continue;
                    ProbePoint(world, x, y, g, min_radius, &cell);
                }
            }
            r.obstacle[c] = cell.obstacle;
            r.vegetation[c] = cell.vegetation;
            if (std::isfinite(cell.surface)) r.surface[c] = cell.surface;
        }
    }
    return r;
}

}  // namespace undergrowth::sim
