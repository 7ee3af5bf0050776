#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/random.hpp"
#include "undergrowth/core/types.hpp"

namespace undergrowth::sim {
namespace {

void CheckMaterial(std::uint8_t m, std::size_t count, const std::string& what) {
    if (m >= count) {
        throw std::invalid_argument(what + ": material id " + std::to_string(m) +
                                    " is not in the table of " + std::to_string(count));
    }
}

// [m] where a descending ray meets the ground beyond the terrain's edge, which goes on level
// with the edge where the ray leaves the terrain; infinite when it does not, or when the ray
// starts outside. Without it a beam that leaves the world vanishes, and the analysis reads the
// world's edge as a cliff with free space under everything in front of it.
double BeyondEdge(const Heightfield& terrain, const Ray& ray) {
    const TerrainData& d = terrain.data();
    const double x1 = d.x0 + (d.nx - 1) * d.resolution;
    const double y1 = d.y0 + (d.ny - 1) * d.resolution;
    const Vec3& o = ray.origin;
    if (!(ray.dir.z < 0.0) || o.x <= d.x0 || o.x >= x1 || o.y <= d.y0 || o.y >= y1) return kInf;
    double t_exit = kInf;
    if (ray.dir.x > 0.0) t_exit = std::min(t_exit, (x1 - o.x) / ray.dir.x);
    if (ray.dir.x < 0.0) t_exit = std::min(t_exit, (d.x0 - o.x) / ray.dir.x);
    if (ray.dir.y > 0.0) t_exit = std::min(t_exit, (y1 - o.y) / ray.dir.y);
    if (ray.dir.y < 0.0) t_exit = std::min(t_exit, (d.y0 - o.y) / ray.dir.y);
    if (!std::isfinite(t_exit)) return kInf;  // vertical: it meets the terrain itself
    const Vec3 edge = ray.At(t_exit);
    const double inset = 0.5 * d.resolution;
    const double z = terrain.Height(std::clamp(edge.x, d.x0 + inset, x1 - inset),
                                    std::clamp(edge.y, d.y0 + inset, y1 - inset));
    if (!std::isfinite(z) || edge.z <= z) return kInf;  // the terrain itself was in the way
    return t_exit + (z - edge.z) / ray.dir.z;
}

}  // namespace

World::World(Heightfield terrain, std::vector<Primitive> shapes, std::vector<Appearance> looks,
             std::vector<float> return_probability, std::uint8_t ground_material, double grid_cell)
    : terrain_(std::move(terrain)),
      shapes_(std::move(shapes)),
      looks_(std::move(looks)),
      return_probability_(std::move(return_probability)),
      ground_material_(ground_material),
      grid_(shapes_, grid_cell) {
    grid_.SetFloor([this](double x0, double y0, double x1, double y1) {
        return terrain_.MinHeight(x0, y0, x1, y1);
    });
    if (shapes_.size() != looks_.size()) {
        throw std::invalid_argument("world: one appearance per shape is needed");
    }
    const std::size_t n = return_probability_.size();
    CheckMaterial(ground_material_, n, "ground");
    for (std::uint8_t m : terrain_.data().veg_material) CheckMaterial(m, n, "grass layer");
    for (std::size_t k = 0; k < looks_.size(); ++k) {
        CheckMaterial(looks_[k].material, n, "object " + std::to_string(k));
        if (!(looks_[k].density >= 0.0F)) {
            throw std::invalid_argument("object " + std::to_string(k) + ": density must be >= 0");
        }
    }
}

void World::NearestObject(const Ray& ray, std::uint64_t ray_key, Hit* best) const {
    grid_.Walk(ray, 0.0, &best->t, [&](const std::uint32_t* items, std::size_t n, double) {
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint32_t k = items[i];
            const Interval in = Intersect(shapes_[k], ray);
            if (in.Empty() || in.exit < 0.0 || in.enter >= best->t) continue;
            const double enter = std::max(in.enter, 0.0);
            double t = enter;
            const float density = looks_[k].density;
            if (density > 0.0F) {
                t = enter + ExponentialDraw(ray_key, kStreamObjects + k) / density;
                if (t > in.exit) continue;  // the beam crossed the volume
            }
            if (t < best->t) {
                best->t = t;
                best->source = static_cast<std::int32_t>(k);
            }
        }
    });
}

Hit World::Cast(const Ray& ray, double t_max, std::uint64_t ray_key) const {
    Hit best;
    best.t = t_max;
    NearestObject(ray, ray_key, &best);
    const TerrainHit ground =
        terrain_.March(ray, 0.0, best.t, ExponentialDraw(ray_key, kStreamGrass));
    if (ground.t < best.t) {
        best.t = ground.t;
        if (ground.vegetation) {
            best.source = kVegetationLayer;
            best.material = terrain_.data().veg_material[ground.cell];
            best.truth = static_cast<std::uint8_t>(Obstacle::kVegetation);
        } else {
            best.source = kGround;
            best.material = ground_material_;
            best.truth = terrain_.data().truth[ground.cell];
        }
    } else if (best.source == kNoReturn) {
        const double t = BeyondEdge(terrain_, ray);
        if (t < best.t) {
            best.t = t;
            best.source = kGround;
            best.material = ground_material_;
            best.truth = static_cast<std::uint8_t>(Obstacle::kNone);
        }
    } else if (best.source >= 0) {
        const auto k = static_cast<std::size_t>(best.source);
        best.material = looks_[k].material;
        best.truth = ObjectTruth(k, ray.At(best.t));
    }
    if (best.source == kNoReturn ||
        Uniform(ray_key, kStreamSurface) > return_probability_[best.material]) {
        return Hit{};
    }
    return best;
}

std::uint8_t World::ObjectTruth(std::size_t k, Vec3 p) const {
    const Appearance& a = looks_[k];
    const double over_ground = p.z - terrain_.Height(p.x, p.y);
    return over_ground >= a.split_height ? a.truth_high : a.truth_low;
}

}  // namespace undergrowth::sim
