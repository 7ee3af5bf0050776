// Exporting the map as world-aligned layers (row = y, column = x, cell [0, 0] at the origin).
#pragma once

#include <string>
#include <vector>

#include "undergrowth/memory/grid_map.hpp"

namespace undergrowth::memory {

/// Names of the layers `Layer` can fill.
const std::vector<std::string>& LayerNames();

/// Fills out (Size() * Size() floats, row-major) with a layer; NaN where the field is unknown.
///   elevation [m], slope [rad], roughness [m^2]: the ground;
///   rating 0..1 and critical 0/1: the worst of ground and parts;
///   obstacle: Obstacle value of the worst part (0 on known fields without one);
///   vegetation 0..1, permeability 0..1, top [m], object: of the worst part;
///   ground: 1 where the ground was seen, else 0;
///   kinds: bit k set when a part of effective Obstacle type k is in the field (several
///   objects stack in one field: grass below, a branch above);
///   known: 1 where anything was observed, else 0 (never NaN).
/// Throws std::invalid_argument for an unknown name.
void Layer(const GridMap& map, const std::string& name, float* out);

/// ROS nav_msgs/OccupancyGrid values: -1 unknown, 100 critical, else round(99 * rating).
void Occupancy(const GridMap& map, std::int8_t* out);

}  // namespace undergrowth::memory
