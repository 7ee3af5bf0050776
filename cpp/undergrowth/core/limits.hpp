// Bounds on input values that the core accepts. Beyond them, float32 storage (world points,
// map fields) no longer resolves a map field, and integer casts of cell indices would overflow.
#pragma once

#include <cmath>

namespace undergrowth {

/// [m] largest magnitude of any coordinate (points, poses, map centre). float32 resolves
/// 8 mm at 1e5 m; georeferenced poses (UTM) must be shifted to a local origin first.
constexpr double kMaxCoordinate = 1e5;

/// True if v is finite and |v| <= kMaxCoordinate.
inline bool InWorld(double v) { return std::abs(v) <= kMaxCoordinate; }  // false for NaN

/// True if x, y and z are all InWorld.
inline bool InWorld(double x, double y, double z) { return InWorld(x) && InWorld(y) && InWorld(z); }

}  // namespace undergrowth
