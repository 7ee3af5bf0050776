// Sensor models: beam tables, azimuth columns, timing, pan, range limits, noise and dropout.
//
// Sensor frame: x forward, y left, z up. A beam of elevation e [rad] in column c points along
// (cos e cos a, cos e sin a, sin e) with azimuth a = Azimuth(c) + Pan(t). Rings are sorted by
// elevation, ring 0 the top beam, for every sensor (the Ouster and RELLIS convention).
#pragma once

#include <string>
#include <vector>

namespace undergrowth::sim {

struct SensorModel {
    std::string name;
    std::vector<double> elevation;  ///< [rad] per ring, ring 0 the top beam (descending).
    int columns = 1;                ///< Azimuth columns per frame; 1: one vertical scan.
    double period = 0.1;            ///< [s] one frame (spinning) or one vertical scan.
    double min_range = 0.0;         ///< [m] nearer returns are discarded.
    double max_range = 100.0;       ///< [m] no return from farther.
    double range_noise = 0.0;       ///< [m] standard deviation of Gaussian range noise.
    double dropout = 0.0;           ///< Probability [0, 1) that a return is lost.
    double pan_amplitude = 0.0;     ///< [rad] the column is panned between -/+ this; 0: fixed.
    double pan_period = 1.0;        ///< [s] one full pan cycle (-A to +A and back).
    bool pan_sine = false;          ///< Sine pan; false: triangle (constant pan speed).

    /// Pan angle [rad] at time t [s]: 0 at t = 0, rising to +pan_amplitude at a quarter cycle.
    double Pan(double t) const;
    /// Azimuth [rad] of column c in the sensor frame before the pan: pi - 2 pi c / columns,
    /// so the sweep starts behind the sensor and turns clockwise seen from above; 0 if 1 column.
    double Azimuth(int column) const;
    /// Time [s] of column c after the start of the frame.
    double ColumnTime(int column) const { return period * column / columns; }
    int Rings() const { return static_cast<int>(elevation.size()); }
};

/// Throws std::invalid_argument naming the first bad field.
void Validate(const SensorModel& s);

/// RAVON's SICK LMS291 in a vertical plane on a pan unit: beams from +90 deg (up) through
/// forward to -90 deg (down) at `resolution_deg` (0.5: 361 beams, 1.0: 181), 75 scans/s,
/// panned +-65 deg at 1 Hz (paper Sec. IV).
SensorModel Lms291Pan(double resolution_deg = 0.5);
/// Velodyne VLP-16: 16 beams from +15 to -15 deg, 2 deg apart; 0.2 deg columns at 10 Hz.
SensorModel Vlp16();
/// Velodyne HDL-64E: upper block +2 to -8.33 deg (1/3 deg), lower block -8.83 to -24.8 deg
/// (about 1/2 deg), 26.8 deg in all; 2083 columns (0.173 deg) at 10 Hz.
SensorModel Hdl64e();
/// Ouster OS1 with 64 (33.2 deg field) or 128 beams (45 deg), uniform; 2048 columns at 10 Hz.
SensorModel Os1(int channels);

/// The built-in model `name` (see BuiltinSensorNames); throws std::invalid_argument if none.
SensorModel BuiltinSensor(const std::string& name);
/// ravon_lms291_pan, vlp16, hdl64, os1_64, os1_128.
std::vector<std::string> BuiltinSensorNames();

}  // namespace undergrowth::sim
