// The whole chain of the paper (Fig. 1): a frame of points in the sensor frame and the
// vehicle's pose in, per-point verdicts, the short-term memory and the virtual sensors out.
#pragma once

#include <vector>

#include "undergrowth/core/config.hpp"
#include "undergrowth/core/pose.hpp"
#include "undergrowth/core/views.hpp"
#include "undergrowth/memory/grid_map.hpp"
#include "undergrowth/scan/scan_analyzer.hpp"
#include "undergrowth/sensors/sector_map.hpp"

namespace undergrowth {

/// Wall time of each stage of one Process call [ms].
struct StageTiming {
    double transform = 0.0;  ///< sensor frame to the gravity-aligned vehicle frame
    double analysis = 0.0;   ///< scan analysis of all columns (Sec. V)
    double map = 0.0;        ///< map update: ground, objects, voxel statistics (Sec. VI)
    double sensors = 0.0;    ///< sector maps (Sec. VII)
    double total = 0.0;
};

class Pipeline {
public:
    /// Throws std::invalid_argument naming the first invalid configuration field.
    explicit Pipeline(const Config& config);

    /// Processes one frame. `points` are in the sensor frame; `world_T_vehicle` is the robot's
    /// pose; `vehicle_T_sensor` the mount (nullptr: the configuration's). The vehicle's roll and
    /// pitch are removed before the analysis, which runs per column (`columns` given, or
    /// azimuth bins). Throws std::invalid_argument if a pose is not a finite rigid transform.
    void Process(const PointsView& points, const double* world_T_vehicle,
                 const ColumnsView* columns, const double* vehicle_T_sensor, double stamp,
                 scan::ScanResult* out, StageTiming* timing);

    const memory::GridMap& Map() const { return map_; }
    memory::GridMap& MutableMap() { return map_; }
    const std::vector<sensors::SectorRegion>& Regions() const { return regions_; }
    /// Replaces the virtual sensors' regions (names must be unique).
    void SetRegions(std::vector<sensors::SectorRegion> regions);
    /// Two maps per region, in region order: all obstacles, then critical ones.
    const std::vector<sensors::SectorMap>& Sensors() const { return sensors_; }
    const Config& config() const { return config_; }
    const Pose& LastPose() const { return last_pose_; }
    /// World points of the last frame, (n, 3) row-major [m] (NaN where the input was).
    const std::vector<float>& WorldPoints() const { return world_; }

    /// Recomputes the sector maps for the vehicle at `world_T_vehicle`.
    void UpdateSensors(const Pose& world_T_vehicle);

private:
    Config config_;
    scan::ScanAnalyzer analyzer_;
    memory::GridMap map_;
    std::vector<sensors::SectorRegion> regions_;
    std::vector<sensors::SectorMap> sensors_;
    std::vector<double> aligned_;    // gravity-aligned vehicle frame, (n, 3)
    std::vector<float> world_;       // world frame, (n, 3)
    std::vector<float> world_next_;  // the frame being processed, until its analysis is done
    Pose mount_;
    Pose last_pose_;
};

}  // namespace undergrowth
