#include "sim/sensor_model.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/geometry.hpp"

namespace undergrowth::sim {
namespace {

constexpr double kDeg = kPi / 180.0;

// n elevations [rad] from `first` to `last` [deg], evenly spaced.
void AppendLinear(double first_deg, double last_deg, int n, std::vector<double>* out) {
    for (int k = 0; k < n; ++k) {
        const double f = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
        out->push_back((first_deg + f * (last_deg - first_deg)) * kDeg);
    }
}

SensorModel Spinning(const char* name, int columns, double min_range, double max_range,
                     double noise) {
    SensorModel s;
    s.name = name;
    s.columns = columns;
    s.period = 0.1;
    s.min_range = min_range;
    s.max_range = max_range;
    s.range_noise = noise;
    s.dropout = 0.01;
    return s;
}

void Fail(const SensorModel& s, const std::string& what) {
    throw std::invalid_argument("sensor '" + s.name + "': " + what);
}

}  // namespace

double SensorModel::Pan(double t) const {
    if (pan_amplitude == 0.0) return 0.0;
    const double phase = t / pan_period - std::floor(t / pan_period);  // [0, 1)
    if (pan_sine) return pan_amplitude * std::sin(2.0 * kPi * phase);
    const double tri =
        phase < 0.25 ? 4.0 * phase : (phase < 0.75 ? 2.0 - 4.0 * phase : 4.0 * phase - 4.0);
    return pan_amplitude * tri;
}

double SensorModel::Azimuth(int column) const {
    if (columns == 1) return 0.0;
    return kPi - 2.0 * kPi * column / columns;
}

void Validate(const SensorModel& s) {
    if (s.elevation.empty()) Fail(s, "elevation: needs at least one beam");
    for (std::size_t k = 0; k < s.elevation.size(); ++k) {
        if (!(std::abs(s.elevation[k]) <= 0.5 * kPi)) Fail(s, "elevation: outside +-90 deg");
        if (k > 0 && !(s.elevation[k] < s.elevation[k - 1])) {
            Fail(s, "elevation: must descend (ring 0 is the top beam)");
        }
    }
    if (s.columns < 1) Fail(s, "columns: must be >= 1");
    if (!(s.period > 0.0)) Fail(s, "period: must be > 0 s");
    if (!(s.min_range >= 0.0)) Fail(s, "min_range: must be >= 0 m");
    if (!(s.max_range > s.min_range) || !std::isfinite(s.max_range)) {
        Fail(s, "max_range: must be finite and > min_range");
    }
    if (!(s.range_noise >= 0.0) || !std::isfinite(s.range_noise)) {
        Fail(s, "range_noise: must be >= 0 m");
    }
    if (!(s.dropout >= 0.0 && s.dropout < 1.0)) Fail(s, "dropout: must be in [0, 1)");
    if (!(s.pan_amplitude >= 0.0 && s.pan_amplitude <= kPi)) {
        Fail(s, "pan_amplitude: must be in [0, 180] deg");
    }
    if (!(s.pan_period > 0.0)) Fail(s, "pan_period: must be > 0 s");
}

SensorModel Lms291Pan(double resolution_deg) {
    SensorModel s;
    s.name = "ravon_lms291_pan";
    const int n = static_cast<int>(std::lround(180.0 / resolution_deg)) + 1;
    if (n < 2 || std::abs((n - 1) * resolution_deg - 180.0) > 1e-9) {
        throw std::invalid_argument("ravon_lms291_pan: resolution must divide 180 deg");
    }
    AppendLinear(90.0, -90.0, n, &s.elevation);
    s.columns = 1;
    s.period = 1.0 / 75.0;  // 75 scans/s
    s.max_range = 80.0;     // data sheet; the paper uses about 20 m of it
    s.range_noise = 0.01;   // about 10 mm statistical error
    s.pan_amplitude = 65.0 * kDeg;
    s.pan_period = 1.0;
    return s;
}

SensorModel Vlp16() {
    SensorModel s = Spinning("vlp16", 1800, 0.5, 100.0, 0.015);  // +-3 cm typical accuracy
    AppendLinear(15.0, -15.0, 16, &s.elevation);
    return s;
}

SensorModel Hdl64e() {
    SensorModel s = Spinning("hdl64", 2083, 1.0, 120.0, 0.01);  // < 2 cm accuracy
    AppendLinear(2.0, -8.33, 32, &s.elevation);
    AppendLinear(-8.83, -24.8, 32, &s.elevation);
    return s;
}

SensorModel Os1(int channels) {
    if (channels != 64 && channels != 128) {
        throw std::invalid_argument("os1: channels must be 64 or 128");
    }
    SensorModel s = Spinning(channels == 64 ? "os1_64" : "os1_128", 2048, 0.3, 120.0, 0.015);
    const double half = channels == 64 ? 16.6 : 22.5;
    AppendLinear(half, -half, channels, &s.elevation);
    return s;
}

SensorModel BuiltinSensor(const std::string& name) {
    if (name == "ravon_lms291_pan") return Lms291Pan();
    if (name == "vlp16") return Vlp16();
    if (name == "hdl64") return Hdl64e();
    if (name == "os1_64") return Os1(64);
    if (name == "os1_128") return Os1(128);
    throw std::invalid_argument("unknown sensor '" + name + "'");
}

std::vector<std::string> BuiltinSensorNames() {
    return {"ravon_lms291_pan", "vlp16", "hdl64", "os1_64", "os1_128"};
}

}  // namespace undergrowth::sim
