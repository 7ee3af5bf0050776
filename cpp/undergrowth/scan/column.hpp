// Geometry of one column: the vertical half-plane through the sensor's foot in which one
// vertical scan (or one azimuth column of a spinning LiDAR) lies. See docs/conventions.md.
#pragma once

#include <cstddef>

#include "undergrowth/core/config.hpp"

namespace undergrowth::scan {

/// A column in the gravity-aligned vehicle frame. In-plane coordinates of a point p:
/// s = (p_xy - foot) . dir [m], z = p_z [m].
struct ColumnFrame {
    double foot_x = 0.0;  ///< [m] sensor foot (sensor origin projected to the xy plane).
    double foot_y = 0.0;  ///< [m]
    double dir_x = 1.0;   ///< unit horizontal direction of the column.
    double dir_y = 0.0;
    double sensor_z = 0.0;  ///< [m] sensor height in the same frame.
    double gr0_s = 0.0;     ///< [m] s of the ground reference gr_0 (at z = 0).

    double S(double x, double y) const { return (x - foot_x) * dir_x + (y - foot_y) * dir_y; }
};

/// s [m] at which the line foot + s * dir last leaves the vehicle footprint (DESIGN.md, gr_0).
/// When the line misses the footprint, the largest s of the footprint's corners projected onto
/// the line: gr_0 then lies beside the vehicle, level with its wheels.
double GroundReferenceS(double foot_x, double foot_y, double dir_x, double dir_y,
                        const VehicleParams& vehicle);

/// Principal horizontal direction of offsets (dx_i, dy_i) from the sensor foot, oriented so that
/// most of the offsets have positive s. Returns false (and leaves dir untouched) when the
/// offsets are all (near) zero and no direction is defined.
bool PrincipalDirection(const double* dx, const double* dy, std::size_t n, double* dir_x,
                        double* dir_y);

/// Builds a frame from the sensor origin and a direction, computing gr_0.
ColumnFrame MakeColumnFrame(double sensor_x, double sensor_y, double sensor_z, double dir_x,
                            double dir_y, const VehicleParams& vehicle);

}  // namespace undergrowth::scan
