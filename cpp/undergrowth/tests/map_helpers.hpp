// Hand-made frames for the grid map tests.
#pragma once

#include <cstdint>
#include <vector>

#include "undergrowth/memory/grid_map.hpp"

namespace undergrowth::testing {

/// A frame of world points with their verdicts, built point by point.
struct FrameBuilder {
    std::vector<float> xyz;
    std::vector<std::uint8_t> label, obstacle;
    std::vector<std::int32_t> cluster;
    std::vector<float> height, slope, roughness;
    Vec3 sensor{0.0, 0.0, 1.4};
    double stamp = 0.0;

    FrameBuilder& Ground(double x, double y, double z = 0.0) {
        return Add(x, y, z, PointClass::kGround, Obstacle::kNone, -1, 0.0);
    }
    FrameBuilder& Object(double x, double y, double h, Obstacle o, std::int32_t c,
                         double ground_z = 0.0) {
        const PointClass cls = h > 2.0   ? PointClass::kSky
                               : h > 0.3 ? PointClass::kFarGround
                                         : PointClass::kNearGround;
        return Add(x, y, ground_z + h, cls, o, c, h);
    }
    FrameBuilder& Add(double x, double y, double z, PointClass cls, Obstacle o, std::int32_t c,
                      double h) {
        xyz.insert(xyz.end(),
                   {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)});
        label.push_back(static_cast<std::uint8_t>(cls));
        obstacle.push_back(static_cast<std::uint8_t>(o));
        cluster.push_back(c);
        height.push_back(static_cast<float>(h));
        slope.push_back(cls == PointClass::kGround ? 0.0F : std::nanf(""));
        roughness.push_back(cls == PointClass::kGround ? 0.0F : std::nanf(""));
        return *this;
    }
    memory::MapFrame Frame() const {
        memory::MapFrame f;
        f.xyz = xyz.data();
        f.n = label.size();
        f.label = label.data();
        f.obstacle = obstacle.data();
        f.cluster = cluster.data();
        f.height = height.data();
        f.slope = slope.data();
        f.roughness = roughness.data();
        f.sensor = sensor;
        f.stamp = stamp;
        return f;
    }
};

inline memory::FieldSummary SummaryAt(const memory::GridMap& m, double x, double y) {
    memory::Index idx;
    if (!m.IndexOf(x, y, &idx)) return {};
    return m.Summary(idx);
}

inline const memory::ObjectPart& PartAt(const memory::GridMap& m, double x, double y,
                                        memory::Slot slot) {
    memory::Index idx;
    m.IndexOf(x, y, &idx);
    return m.At(idx).parts[static_cast<int>(slot)];
}

}  // namespace undergrowth::testing
