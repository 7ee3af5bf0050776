// Virtual sensors (paper Sec. VII): sector maps defined relative to the robot that read the
// short-term memory, one map over all obstacles and one over critical obstacles per region.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "undergrowth/core/config.hpp"
#include "undergrowth/core/pose.hpp"
#include "undergrowth/memory/grid_map.hpp"

namespace undergrowth::sensors {

enum class SectorKind : std::uint8_t { kPolar = 0, kCartesian = 1 };

/// A region of the vehicle frame (x forward, y left) split into sectors.
struct SectorRegion {
    std::string name;
    SectorKind kind = SectorKind::kPolar;
    // Polar: sectors of `sector_width` [rad] over `fov` [rad] centred on `heading` [rad],
    // seen from (origin_x, origin_y) [m], out to `range` [m].
    double origin_x = 0.0;
    double origin_y = 0.0;
    double heading = 0.0;
    double fov = 3.14159265358979;
    double sector_width = 0.174532925;
    double range = 10.0;
    // Cartesian: the box [x0, x1) x [y0, y1) [m] split into nx (along x) by ny (along y) cells.
    double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
    int nx = 1, ny = 1;

    int Sectors() const;
};

/// [sectors] most sectors one region may have (a larger one is a typo, not a sensor).
constexpr int kMaxSectors = 100000;

/// "" if the region is usable, else what is wrong with it, naming it: a non-finite value, an
/// empty extent (range, fov or sector width <= 0, x1 <= x0, nx < 1, ...), a fov over 360
/// degrees, or more than kMaxSectors sectors.
std::string CheckRegion(const SectorRegion& region);

/// The default regions of RAVON: a front polar map, front lanes, both sides and the rear.
std::vector<SectorRegion> DefaultRegions(const Config& config);

/// One sector map. Per sector: the shortest distance [m] from the vehicle's footprint to an
/// obstacle in it (infinity if none), that obstacle's rating and type, and how many obstacle
/// fields the sector holds. Polar maps give each sector's bearing [rad], Cartesian maps each
/// cell's centre [m], in the vehicle frame.
struct SectorMap {
    std::string name;
    SectorKind kind = SectorKind::kPolar;
    bool critical_only = false;
    std::vector<float> distance;
    std::vector<float> rating;
    std::vector<std::uint8_t> type;
    std::vector<std::int32_t> count;
    std::vector<float> angle;     ///< polar: bearing of each sector's middle [rad]
    std::vector<float> centre_x;  ///< Cartesian: cell centres [m]
    std::vector<float> centre_y;
};

/// [m] distance of the vehicle-frame point (x, y) from the footprint (0 inside).
double FootprintDistance(const VehicleParams& v, double x, double y);

/// The sector of `region` that holds the vehicle-frame point (x, y) [m], or -1 outside it:
/// polar sectors by bearing from the apex within the range, Cartesian cells row-major (x
/// index times ny plus y index) over [x0, x1) x [y0, y1).
int SectorOf(const SectorRegion& region, double x, double y);

/// Fills `all` (every obstacle but harmless overhangs) and `critical` (critical ones only) for
/// `region` from the map, with the vehicle at world_T_vehicle (only its heading and position
/// matter: the map is 2D).
void FillSectorMaps(const memory::GridMap& map, const Pose& world_T_vehicle,
                    const VehicleParams& vehicle, const SectorRegion& region, SectorMap* all,
                    SectorMap* critical);

}  // namespace undergrowth::sensors
