#include "sim/object_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace undergrowth::sim {
namespace {

constexpr int kMaxCellsPerSide = 8192;
constexpr double kPad = 1e-3;  // [m] widens z ranges, so flat disks are met by grazing rays

struct CellRange {
    int x0, x1, y0, y1;
};

}  // namespace

ObjectGrid::ObjectGrid(const std::vector<Primitive>& shapes, double cell) : cell_(cell) {
    if (shapes.empty()) return;
    if (!(cell > 0.0)) throw std::invalid_argument("object grid: cell size must be > 0");
    std::vector<Vec3> lo(shapes.size());
    std::vector<Vec3> hi(shapes.size());
    Vec3 box_lo{kInf, kInf, kInf};
    Vec3 box_hi{-kInf, -kInf, -kInf};
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        Bounds(shapes[k], &lo[k], &hi[k]);
        lo[k].z -= kPad;
        hi[k].z += kPad;
        if (!std::isfinite(lo[k].x + lo[k].y + lo[k].z + hi[k].x + hi[k].y + hi[k].z)) {
            throw std::invalid_argument("object grid: object " + std::to_string(k) +
                                        " is unbounded or not finite");
        }
        box_lo = {std::min(box_lo.x, lo[k].x), std::min(box_lo.y, lo[k].y),
                  std::min(box_lo.z, lo[k].z)};
        box_hi = {std::max(box_hi.x, hi[k].x), std::max(box_hi.y, hi[k].y),
                  std::max(box_hi.z, hi[k].z)};
    }
    x0_ = box_lo.x;
    y0_ = box_lo.y;
    z_lo_ = box_lo.z;
    z_hi_ = box_hi.z;
    nx_ = std::max(1, static_cast<int>(std::ceil((box_hi.x - x0_) / cell)));
    ny_ = std::max(1, static_cast<int>(std::ceil((box_hi.y - y0_) / cell)));
    if (nx_ > kMaxCellsPerSide || ny_ > kMaxCellsPerSide) {
        throw std::invalid_argument("object grid: objects span too large an area for the cell");
    }
    x1_ = x0_ + nx_ * cell;
    y1_ = y0_ + ny_ * cell;
    auto range = [&](std::size_t k) {
        auto at = [&](double v, double v0, int n) {
            return std::clamp(static_cast<int>(std::floor((v - v0) / cell)), 0, n - 1);
        };
        return CellRange{at(lo[k].x, x0_, nx_), at(hi[k].x, x0_, nx_), at(lo[k].y, y0_, ny_),
                         at(hi[k].y, y0_, ny_)};
    };
    const auto cells = static_cast<std::size_t>(nx_) * ny_;
    std::vector<std::uint32_t> count(cells + 1, 0);
    cell_lo_.assign(cells, static_cast<float>(kInf));
    cell_hi_.assign(cells, static_cast<float>(-kInf));
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        const CellRange r = range(k);
        for (int j = r.y0; j <= r.y1; ++j) {
            for (int i = r.x0; i <= r.x1; ++i) {
                const auto c = static_cast<std::size_t>(j) * nx_ + i;
                ++count[c + 1];
                cell_lo_[c] = std::min(cell_lo_[c], static_cast<float>(lo[k].z));
                cell_hi_[c] = std::max(cell_hi_[c], static_cast<float>(hi[k].z));
            }
        }
    }
    for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
    offsets_ = count;
    items_.resize(offsets_.back());
    for (std::size_t k = 0; k < shapes.size(); ++k) {
        const CellRange r = range(k);
        for (int j = r.y0; j <= r.y1; ++j) {
            for (int i = r.x0; i <= r.x1; ++i) {
                items_[count[static_cast<std::size_t>(j) * nx_ + i]++] =
                    static_cast<std::uint32_t>(k);
            }
        }
    }
}

std::pair<const std::uint32_t*, std::size_t> ObjectGrid::At(double x, double y) const {
    if (nx_ == 0 || !(x >= x0_ && x <= x1_ && y >= y0_ && y <= y1_)) return {nullptr, 0};
    const int i = std::min(static_cast<int>((x - x0_) / cell_), nx_ - 1);
    const int j = std::min(static_cast<int>((y - y0_) / cell_), ny_ - 1);
    const auto c = static_cast<std::size_t>(j) * nx_ + i;
    return {items_.data() + offsets_[c], offsets_[c + 1] - offsets_[c]};
}

}  // namespace undergrowth::sim
