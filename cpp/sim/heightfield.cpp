#include "sim/heightfield.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace undergrowth::sim {
namespace {

void CheckSize(std::size_t got, std::size_t want, const char* name) {
    if (got != want) {
        throw std::invalid_argument(std::string("terrain ") + name + ": expected " +
                                    std::to_string(want) + " values, got " + std::to_string(got));
    }
}

}  // namespace

Heightfield::Heightfield(TerrainData data) : data_(std::move(data)) {
    if (data_.nx < 2 || data_.ny < 2) throw std::invalid_argument("terrain: needs 2 x 2 nodes");
    if (!(data_.resolution > 0.0)) throw std::invalid_argument("terrain: resolution must be > 0");
    cx_ = data_.nx - 1;
    cy_ = data_.ny - 1;
    const auto cells = static_cast<std::size_t>(cx_) * cy_;
    CheckSize(data_.height.size(), static_cast<std::size_t>(data_.nx) * data_.ny, "height");
    CheckSize(data_.truth.size(), cells, "truth");
    CheckSize(data_.veg_height.size(), cells, "veg_height");
    CheckSize(data_.veg_density.size(), cells, "veg_density");
    CheckSize(data_.veg_material.size(), cells, "veg_material");
    inv_res_ = 1.0 / data_.resolution;
    x1_ = data_.x0 + cx_ * data_.resolution;
    y1_ = data_.y0 + cy_ * data_.resolution;
    Level base{cx_, cy_, data_.resolution, 1.0 / data_.resolution, std::vector<float>(cells)};
    z_lo_ = kInf;
    z_hi_ = -kInf;
    for (int j = 0; j < cy_; ++j) {
        for (int i = 0; i < cx_; ++i) {
            const float* row0 = &data_.height[static_cast<std::size_t>(j) * data_.nx + i];
            const float* row1 = row0 + data_.nx;
            const float lo = std::min({row0[0], row0[1], row1[0], row1[1]});
            const float hi = std::max({row0[0], row0[1], row1[0], row1[1]});
            const auto c = static_cast<std::size_t>(j) * cx_ + i;
            if (!std::isfinite(lo) || !std::isfinite(hi) || !(data_.veg_height[c] >= 0.0F)) {
                throw std::invalid_argument("terrain: heights must be finite, grass >= 0");
            }
            base.hi[c] = hi + data_.veg_height[c];
            z_lo_ = std::min<double>(z_lo_, lo);
            z_hi_ = std::max<double>(z_hi_, base.hi[c]);
        }
    }
    levels_.push_back(std::move(base));
    while (std::max(levels_.back().nx, levels_.back().ny) > kTile) levels_.push_back(Coarser());
}

Heightfield::Level Heightfield::Coarser() const {
    const Level& fine = levels_.back();
    Level c{(fine.nx + kTile - 1) / kTile,
            (fine.ny + kTile - 1) / kTile,
            fine.size * kTile,
            1.0 / (fine.size * kTile),
            {}};
    c.hi.assign(static_cast<std::size_t>(c.nx) * c.ny, -static_cast<float>(kInf));
    for (int j = 0; j < fine.ny; ++j) {
        for (int i = 0; i < fine.nx; ++i) {
            float& v = c.hi[static_cast<std::size_t>(j / kTile) * c.nx + i / kTile];
            v = std::max(v, fine.hi[static_cast<std::size_t>(j) * fine.nx + i]);
        }
    }
    return c;
}

int Heightfield::CellAt(double x, double y) const {
    if (!(x >= data_.x0 && x <= x1_ && y >= data_.y0 && y <= y1_)) return -1;
    const int i = std::min(static_cast<int>((x - data_.x0) / data_.resolution), cx_ - 1);
    const int j = std::min(static_cast<int>((y - data_.y0) / data_.resolution), cy_ - 1);
    return j * cx_ + i;
}

double Heightfield::MinHeight(double x0, double y0, double x1, double y1) const {
    if (x0 < data_.x0 || y0 < data_.y0 || x1 > x1_ || y1 > y1_) return -kInf;
    const int i0 = static_cast<int>(std::floor((x0 - data_.x0) * inv_res_));
    const int j0 = static_cast<int>(std::floor((y0 - data_.y0) * inv_res_));
    const int i1 = std::min(static_cast<int>(std::ceil((x1 - data_.x0) * inv_res_)), cx_);
    const int j1 = std::min(static_cast<int>(std::ceil((y1 - data_.y0) * inv_res_)), cy_);
    float lo = static_cast<float>(kInf);
    for (int j = j0; j <= j1; ++j) {
        const float* row = &data_.height[static_cast<std::size_t>(j) * data_.nx];
        lo = std::min(lo, *std::min_element(row + i0, row + i1 + 1));
    }
    return lo;
}

double Heightfield::Height(double x, double y) const {
    const int c = CellAt(x, y);
    if (c < 0) return std::nan("");
    return HeightInCell(c % cx_, c / cx_, x, y);
}

double Heightfield::HeightInCell(int i, int j, double x, double y) const {
    const double u = std::clamp((x - data_.x0) * inv_res_ - i, 0.0, 1.0);
    const double v = std::clamp((y - data_.y0) * inv_res_ - j, 0.0, 1.0);
    const float* row0 = &data_.height[static_cast<std::size_t>(j) * data_.nx + i];
    const float* row1 = row0 + data_.nx;
    // Lower-right triangle (00, 10, 11) where u >= v, upper-left (00, 01, 11) otherwise.
    if (u >= v) return row0[0] + u * (row0[1] - row0[0]) + v * (row1[1] - row0[1]);
    return row0[0] + v * (row1[0] - row0[0]) + u * (row1[1] - row1[0]);
}

}  // namespace undergrowth::sim
