#include "sim/scanner.hpp"

#include <cmath>

#include "sim/random.hpp"

namespace undergrowth::sim {
namespace {

// What one beam reports, if anything: the measured range [m] and the true hit.
bool Measure(const World& world, const SensorModel& m, const Ray& ray, std::uint64_t key,
             double* range, Hit* hit) {
    *hit = world.Cast(ray, m.max_range, key);
    if (!std::isfinite(hit->t) || hit->t < m.min_range) return false;
    if (m.dropout > 0.0 && Uniform(key, kStreamDropout) <= m.dropout) return false;
    *range = hit->t;
    if (m.range_noise > 0.0) *range += m.range_noise * NormalDraw(key, kStreamNoise);
    return *range > 0.0;
}

}  // namespace

void ScanPoints::Reserve(std::size_t n) {
    xyz.reserve(3 * n);
    range.reserve(n);
    time.reserve(n);
    pan.reserve(n);
    column.reserve(n);
    ring.reserve(n);
    source.reserve(n);
    material.reserve(n);
    truth.reserve(n);
}

void CastScan(const World& world, const SensorModel& model, const Rigid& world_T_mount, double t,
              std::uint64_t scan_key, std::int32_t column_base, ScanPoints* out) {
    Validate(model);
    const int rings = model.Rings();
    std::vector<double> cos_el(rings);
    std::vector<double> sin_el(rings);
    for (int k = 0; k < rings; ++k) {
        cos_el[k] = std::cos(model.elevation[k]);
        sin_el[k] = std::sin(model.elevation[k]);
    }
    out->Reserve(out->size() + static_cast<std::size_t>(rings) * model.columns);
    for (int c = 0; c < model.columns; ++c) {
        const double time = t + model.ColumnTime(c);
        const double pan = model.Pan(time);
        const double azimuth = model.Azimuth(c) + pan;
        const double ca = std::cos(azimuth);
        const double sa = std::sin(azimuth);
        for (int k = 0; k < rings; ++k) {
            const Vec3 dir{cos_el[k] * ca, cos_el[k] * sa, sin_el[k]};  // mount frame
            const Ray ray{world_T_mount.t, world_T_mount.Rotate(dir)};
            const std::uint64_t key = RayKey(scan_key, static_cast<std::uint64_t>(c) * rings + k);
            double range = 0.0;
            Hit hit;
            if (!Measure(world, model, ray, key, &range, &hit)) continue;
            out->xyz.push_back(static_cast<float>(range * dir.x));
            out->xyz.push_back(static_cast<float>(range * dir.y));
            out->xyz.push_back(static_cast<float>(range * dir.z));
            out->range.push_back(static_cast<float>(range));
            out->time.push_back(time);
            out->pan.push_back(static_cast<float>(pan));
            out->column.push_back(column_base + c);
            out->ring.push_back(k);
            out->source.push_back(hit.source);
            out->material.push_back(hit.material);
            out->truth.push_back(hit.truth);
        }
    }
}

}  // namespace undergrowth::sim
