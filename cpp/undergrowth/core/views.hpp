// Non-owning views of caller memory (numpy arrays at the binding edge, std::vector in C++).
// Strides are in elements, so any row-major, column-major or sliced (N, 3) array is read
// without a copy.
#pragma once

#include <cstddef>
#include <cstdint>

namespace undergrowth {

/// A 3D point or vector [m].
struct Vec3 {
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;
};

/// An (N, 3) array of float32 or float64 coordinates [m].
struct PointsView {
    const float* f32 = nullptr;  ///< set one of f32 / f64 (or neither when n == 0).
    const double* f64 = nullptr;
    std::size_t n = 0;
    std::int64_t row_stride = 3;  ///< [elements] between consecutive points.
    std::int64_t col_stride = 1;  ///< [elements] between x, y and z of one point.

    static PointsView Of(const float* data, std::size_t n) { return {data, nullptr, n, 3, 1}; }
    static PointsView Of(const double* data, std::size_t n) { return {nullptr, data, n, 3, 1}; }

    double At(std::size_t i, int axis) const {
        const std::int64_t k = static_cast<std::int64_t>(i) * row_stride + axis * col_stride;
        return f64 != nullptr ? f64[k] : static_cast<double>(f32[k]);
    }
};

/// An (N,) array of int32 column ids, one per point.
struct ColumnsView {
    const std::int32_t* data = nullptr;
    std::size_t n = 0;
    std::int64_t stride = 1;  ///< [elements]

    std::int32_t At(std::size_t i) const { return data[static_cast<std::int64_t>(i) * stride]; }
};

}  // namespace undergrowth
