#include "undergrowth/pipeline/pipeline.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "undergrowth/core/limits.hpp"

namespace undergrowth {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

Pose Checked(const double* m, const char* name) {
    const std::string error = CheckRigid(m, name);
    if (!error.empty()) throw std::invalid_argument(error);
    return Pose::FromMatrix(m);
}

}  // namespace

Pipeline::Pipeline(const Config& config)
    : config_(config), analyzer_(config), map_(config), regions_(sensors::DefaultRegions(config)) {
    const MountParams& m = config_.mount;
    mount_ = Pose::FromXyzRpy(m.x, m.y, m.z, m.roll_deg * kDegToRad, m.pitch_deg * kDegToRad,
                              m.yaw_deg * kDegToRad);
    sensors_.resize(2 * regions_.size());
}

void Pipeline::SetRegions(std::vector<sensors::SectorRegion> regions) {
    std::set<std::string> names;
    for (const auto& r : regions) {
        if (r.name.empty() || !names.insert(r.name).second) {
            throw std::invalid_argument("regions: names must be unique and not empty ('" + r.name +
                                        "')");
        }
        const std::string error = sensors::CheckRegion(r);
        if (!error.empty()) throw std::invalid_argument(error);
    }
    regions_ = std::move(regions);
    sensors_.assign(2 * regions_.size(), sensors::SectorMap{});
    if (map_.Placed()) UpdateSensors(last_pose_);
}

void Pipeline::UpdateSensors(const Pose& world_T_vehicle) {
    for (std::size_t k = 0; k < regions_.size(); ++k) {
        sensors::FillSectorMaps(map_, world_T_vehicle, config_.vehicle, regions_[k],
                                &sensors_[2 * k], &sensors_[2 * k + 1]);
    }
}

void Pipeline::Process(const PointsView& points, const double* world_T_vehicle,
                       const ColumnsView* columns, const double* vehicle_T_sensor, double stamp,
                       scan::ScanResult* out, StageTiming* timing) {
    const auto t0 = Clock::now();
    const Pose pose = Checked(world_T_vehicle, "pose");
    const Pose mount =
        vehicle_T_sensor != nullptr ? Checked(vehicle_T_sensor, "sensor_pose") : mount_;
    if (!std::isfinite(stamp)) throw std::invalid_argument("stamp: must be finite");
    // 1. Sensor frame -> gravity-aligned vehicle frame: the mount, then the vehicle's tilt;
    // in the same pass the world points for the map (position + heading * aligned points),
    // into a buffer that becomes world_ only once the analysis has taken the frame.
    const Pose tilt = pose.Tilt();
    const Pose aligned_T_sensor = tilt * mount;
    const Vec3 sensor{aligned_T_sensor.t[0], aligned_T_sensor.t[1], aligned_T_sensor.t[2]};
    const Pose heading = Pose::FromXyzRpy(pose.t[0], pose.t[1], pose.t[2], 0, 0, pose.Yaw());
    const Vec3 sensor_world = heading.Apply(sensor);
    if (!InWorld(sensor_world.x, sensor_world.y, sensor_world.z)) {  // before any state changes
        std::ostringstream os;
        os << "sensor_pose: the sensor's world position (pose + mount) is beyond " << kMaxCoordinate
           << " m";
        throw std::invalid_argument(os.str());
    }
    const std::size_t n = points.n;
    aligned_.resize(3 * n);
    world_next_.resize(3 * n);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 p{points.At(i, 0), points.At(i, 1), points.At(i, 2)};
        // NaN, inf and coordinates beyond kMaxCoordinate become NaN: UNKNOWN, never stored.
        const Vec3 q = InWorld(p.x, p.y, p.z) ? aligned_T_sensor.Apply(p) : Vec3{nan, nan, nan};
        aligned_[3 * i] = q.x, aligned_[3 * i + 1] = q.y, aligned_[3 * i + 2] = q.z;
        const Vec3 w = heading.Apply(q);
        world_next_[3 * i] = static_cast<float>(w.x);
        world_next_[3 * i + 1] = static_cast<float>(w.y);
        world_next_[3 * i + 2] = static_cast<float>(w.z);
    }
    const auto t1 = Clock::now();
    // 2. The scan analysis (Sec. V), column by column, from the ground the footprint stands
    //    on: the vehicle's x-y plane, tilted into the aligned frame (normal: its z axis).
    //    (A vehicle tilted by more than 84 degrees, on its side or upside down, has no ground
    //    under it to speak of: level.)
    const double nz = tilt.r[8];
    if (nz > 0.1) {
        analyzer_.SetFootprintPlane(-tilt.r[2] / nz, -tilt.r[5] / nz);
    } else {
        analyzer_.SetFootprintPlane(0.0, 0.0);
    }
    analyzer_.AnalyzeCloud(PointsView::Of(aligned_.data(), n), sensor, columns, out);
    const auto t2 = Clock::now();
    // 3. The short-term memory (Sec. VI).
    world_.swap(world_next_);
    map_.Recentre(pose.t[0], pose.t[1]);
    memory::MapFrame frame;
    frame.xyz = world_.data();
    frame.n = n;
    frame.label = out->label.data();
    frame.obstacle = out->obstacle.data();
    frame.cluster = out->cluster.data();
    frame.height = out->ground_distance.data();
    frame.slope = out->local_slope.data();
    frame.roughness = out->local_roughness.data();
    frame.sensor = sensor_world;
    frame.stamp = stamp;
    map_.Insert(frame);
    const auto t3 = Clock::now();
    // 4. The virtual sensors (Sec. VII).
    last_pose_ = pose;
    UpdateSensors(pose);
    const auto t4 = Clock::now();
    if (timing != nullptr) {
        timing->transform = Ms(t0, t1);
        timing->analysis = Ms(t1, t2);
        timing->map = Ms(t2, t3);
        timing->sensors = Ms(t3, t4);
        timing->total = Ms(t0, t4);
    }
}

}  // namespace undergrowth
