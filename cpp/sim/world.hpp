// A simulated off-road world: terrain with a grass layer, and solid or permeable objects, each
// with a material and a truth class. Casts single rays with Beer-Lambert vegetation.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/heightfield.hpp"
#include "sim/object_grid.hpp"
#include "sim/primitives.hpp"

namespace undergrowth::sim {

/// What an object's returns are made of and what they mean.
struct Appearance {
    std::uint8_t material = 0;    ///< Material id: index into the world's material table.
    float density = 0.0F;         ///< [1/m] Beer-Lambert density; 0: solid (the surface returns).
    std::uint8_t truth_low = 0;   ///< Obstacle code of returns lower than split_height.
    std::uint8_t truth_high = 0;  ///< Obstacle code of returns at or above split_height.
    float split_height = static_cast<float>(kInf);  ///< [m] over the ground beneath the return.
};

/// Where a return came from: an object index >= 0, or one of these.
enum Source : std::int32_t {
    kNoReturn = -1,
    kGround = -2,           ///< the terrain surface
    kVegetationLayer = -3,  ///< the terrain's grass layer
};

/// The first return of a ray.
struct Hit {
    double t = kInf;  ///< [m] range; infinite: no return.
    std::int32_t source = kNoReturn;
    std::uint8_t material = 0;  ///< material id
    std::uint8_t truth = 0;     ///< Obstacle code
};

class World {
public:
    /// return_probability: per material id, the chance [0, 1] a surface of it returns a beam
    /// (water reflects most beams away). Throws std::invalid_argument on inconsistent input.
    World(Heightfield terrain, std::vector<Primitive> shapes, std::vector<Appearance> looks,
          std::vector<float> return_probability, std::uint8_t ground_material,
          double grid_cell = 1.0);

    /// The first return along the ray (unit dir, world frame) up to t_max [m]: a solid surface,
    /// or a stop inside a permeable volume. Permeable volumes stop the beam after an Exp(1)
    /// optical depth (Beer-Lambert); overlapping volumes compete, each with its own draw, so
    /// the result depends only on (ray_key, the world), not on the order of the search.
    Hit Cast(const Ray& ray, double t_max, std::uint64_t ray_key) const;

    /// The truth class of a return at world point p from object k (splits at height over ground).
    std::uint8_t ObjectTruth(std::size_t k, Vec3 p) const;

    const Heightfield& terrain() const { return terrain_; }
    const std::vector<Primitive>& shapes() const { return shapes_; }
    const std::vector<Appearance>& looks() const { return looks_; }
    const ObjectGrid& grid() const { return grid_; }
    std::size_t Materials() const { return return_probability_.size(); }

private:
    void NearestObject(const Ray& ray, std::uint64_t ray_key, Hit* best) const;

    Heightfield terrain_;
    std::vector<Primitive> shapes_;
    std::vector<Appearance> looks_;
    std::vector<float> return_probability_;
    std::uint8_t ground_material_;
    ObjectGrid grid_;
};

}  // namespace undergrowth::sim
