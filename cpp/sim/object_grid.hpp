// A uniform 2D grid over the objects' footprints: a ray visits only the objects in the cells
// its xy projection crosses, nearest cell first.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/grid_walk.hpp"
#include "sim/primitives.hpp"

namespace undergrowth::sim {

class ObjectGrid {
public:
    ObjectGrid() = default;
    /// Registers every shape in each `cell` [m] square cell its world bounds overlap.
    ObjectGrid(const std::vector<Primitive>& shapes, double cell);

    /// Sets each cell's floor [m] to floor(x0, y0, x1, y1) of its rectangle [m]: a ray that
    /// dips below a cell's floor has met the ground there, so the walk ends with that cell.
    template <class Floor>
    void SetFloor(Floor&& floor) {
        floor_.assign(cell_lo_.size(), static_cast<float>(-kInf));
        for (int j = 0; j < ny_; ++j) {
            for (int i = 0; i < nx_; ++i) {
                floor_[static_cast<std::size_t>(j) * nx_ + i] =
                    static_cast<float>(floor(x0_ + i * cell_, y0_ + j * cell_,
                                             x0_ + (i + 1) * cell_, y0_ + (j + 1) * cell_));
            }
        }
    }

    /// Shape indices registered in the cell holding world (x, y) [m]; empty outside.
    std::pair<const std::uint32_t*, std::size_t> At(double x, double y) const;

    /// Calls visit(indices, count, t_exit) for the cells the ray crosses within [t0, *t_limit]
    /// [m], in order, skipping cells whose objects lie above or below the ray there. The
    /// visitor may lower *t_limit (it found a return); the walk stops when a cell ends past it.
    /// A shape spanning several cells is visited in each.
    template <class Visit>
    void Walk(const Ray& ray, double t0, const double* t_limit, Visit&& visit) const {
        if (nx_ == 0) return;
        const Interval in = ClipToBox(ray, {x0_, y0_, z_lo_}, {x1_, y1_, z_hi_}, t0, *t_limit);
        if (in.Empty()) return;
        GridWalk walk(ray, in.enter, x0_, y0_, cell_, 0, nx_ - 1, 0, ny_ - 1);
        double t = in.enter;
        for (;;) {
            const double t_end = std::min(in.exit, *t_limit);
            const double t_out = std::min(walk.Exit(), t_end);
            const auto c = static_cast<std::size_t>(walk.iy()) * nx_ + walk.ix();
            const std::uint32_t begin = offsets_[c];
            const std::uint32_t end = offsets_[c + 1];
            const double za = ray.origin.z + ray.dir.z * t;
            const double zb = ray.origin.z + ray.dir.z * t_out;
            if (end > begin && std::max(za, zb) >= cell_lo_[c] && std::min(za, zb) <= cell_hi_[c]) {
                visit(&items_[begin], static_cast<std::size_t>(end - begin), t_out);
            }
            if (!floor_.empty() && std::min(za, zb) < floor_[c]) return;
            if (t_out >= std::min(in.exit, *t_limit) || !walk.Step()) return;
            t = t_out;
        }
    }

private:
    double x0_ = 0.0, y0_ = 0.0, x1_ = 0.0, y1_ = 0.0, z_lo_ = 0.0, z_hi_ = 0.0;
    double cell_ = 1.0;
    int nx_ = 0, ny_ = 0;
    std::vector<std::uint32_t> offsets_;    // per cell: first index into items_ (CSR)
    std::vector<std::uint32_t> items_;      // shape indices
    std::vector<float> cell_lo_, cell_hi_;  // [m] z range of the cell's shapes
    std::vector<float> floor_;              // [m] lowest ground in the cell
};

}  // namespace undergrowth::sim
