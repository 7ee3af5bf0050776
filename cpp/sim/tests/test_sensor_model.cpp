#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "sim/geometry.hpp"
#include "sim/sensor_model.hpp"

namespace undergrowth::sim {
namespace {

constexpr double kDeg = kPi / 180.0;

double SpacingDeg(const SensorModel& s, int k) {
    return (s.elevation[k] - s.elevation[k + 1]) / kDeg;
}

TEST(SensorModel, Vlp16DataSheet) {
    const SensorModel s = Vlp16();
    ASSERT_EQ(s.Rings(), 16);
    EXPECT_NEAR(s.elevation.front() / kDeg, 15.0, 1e-9);
    EXPECT_NEAR(s.elevation.back() / kDeg, -15.0, 1e-9);
    for (int k = 0; k + 1 < 16; ++k) EXPECT_NEAR(SpacingDeg(s, k), 2.0, 1e-9);
    EXPECT_NEAR(360.0 / s.columns, 0.2, 1e-9);  // at 10 Hz
    EXPECT_NEAR(s.period, 0.1, 1e-12);
    EXPECT_EQ(s.max_range, 100.0);
}

TEST(SensorModel, Hdl64eDataSheet) {
    const SensorModel s = Hdl64e();
    ASSERT_EQ(s.Rings(), 64);
    EXPECT_NEAR(s.elevation.front() / kDeg, 2.0, 1e-9);
    EXPECT_NEAR(s.elevation.back() / kDeg, -24.8, 1e-9);  // 26.8 deg field of view
    for (int k = 0; k + 1 < 32; ++k) EXPECT_NEAR(SpacingDeg(s, k), 1.0 / 3.0, 0.005);
    EXPECT_NEAR(s.elevation[31] / kDeg, -8.33, 1e-9);
    EXPECT_NEAR(s.elevation[32] / kDeg, -8.83, 1e-9);
    for (int k = 32; k + 1 < 64; ++k) EXPECT_NEAR(SpacingDeg(s, k), 0.5, 0.02);
    EXPECT_NEAR(360.0 / s.columns, 0.17, 0.005);
    EXPECT_EQ(s.max_range, 120.0);
}

TEST(SensorModel, OusterOs1DataSheets) {
    const SensorModel s64 = Os1(64);
    const SensorModel s128 = Os1(128);
    ASSERT_EQ(s64.Rings(), 64);
    ASSERT_EQ(s128.Rings(), 128);
    EXPECT_NEAR((s64.elevation.front() - s64.elevation.back()) / kDeg, 33.2, 1e-9);
    EXPECT_NEAR((s128.elevation.front() - s128.elevation.back()) / kDeg, 45.0, 1e-9);
    EXPECT_NEAR(s64.elevation.front() + s64.elevation.back(), 0.0, 1e-12);  // symmetric
    for (int k = 0; k + 1 < 64; ++k) EXPECT_NEAR(SpacingDeg(s64, k), 33.2 / 63.0, 1e-9);
    EXPECT_EQ(s64.columns, 2048);
    EXPECT_EQ(s128.columns, 2048);
    EXPECT_EQ(s64.name, "os1_64");
    EXPECT_THROW(Os1(32), std::invalid_argument);
}

TEST(SensorModel, Lms291PanOfThePaper) {
    const SensorModel half = Lms291Pan(0.5);
    const SensorModel one = Lms291Pan(1.0);
    EXPECT_EQ(half.Rings(), 361);
    EXPECT_EQ(one.Rings(), 181);
    EXPECT_NEAR(half.elevation.front() / kDeg, 90.0, 1e-9);
    EXPECT_NEAR(half.elevation.back() / kDeg, -90.0, 1e-9);
    EXPECT_NEAR(half.elevation[180], 0.0, 1e-12);  // straight ahead
    EXPECT_EQ(half.columns, 1);
    EXPECT_NEAR(1.0 / half.period, 75.0, 1e-9);
    EXPECT_THROW(Lms291Pan(0.7), std::invalid_argument);
}

TEST(SensorModel, TrianglePanAndSinePan) {
    SensorModel s = Lms291Pan();
    const double a = 65.0 * kDeg;
    EXPECT_NEAR(s.Pan(0.0), 0.0, 1e-12);
    EXPECT_NEAR(s.Pan(0.125), 0.5 * a, 1e-12);  // constant speed
    EXPECT_NEAR(s.Pan(0.25), a, 1e-12);
    EXPECT_NEAR(s.Pan(0.5), 0.0, 1e-12);
    EXPECT_NEAR(s.Pan(0.75), -a, 1e-12);
    EXPECT_NEAR(s.Pan(1.25), a, 1e-12);  // 1 Hz
    s.pan_sine = true;
    EXPECT_NEAR(s.Pan(0.125), a * std::sin(kPi / 4.0), 1e-12);
    EXPECT_EQ(Vlp16().Pan(0.3), 0.0);
}

TEST(SensorModel, ColumnsSweepClockwiseFromBehind) {
    const SensorModel s = Os1(64);
    EXPECT_NEAR(s.Azimuth(0), kPi, 1e-12);
    EXPECT_NEAR(s.Azimuth(1024), 0.0, 1e-12);
    EXPECT_NEAR(s.Azimuth(512), 0.5 * kPi, 1e-12);  // left, a quarter turn before forward
    EXPECT_NEAR(s.ColumnTime(1024), 0.05, 1e-12);
    EXPECT_EQ(Lms291Pan().Azimuth(0), 0.0);
}

TEST(SensorModel, ValidateNamesTheField) {
    SensorModel s = Vlp16();
    s.dropout = 1.0;
    try {
        Validate(s);
        FAIL() << "expected an exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("dropout"), std::string::npos);
    }
    s = Vlp16();
    std::swap(s.elevation[0], s.elevation[1]);
    EXPECT_THROW(Validate(s), std::invalid_argument);
    EXPECT_THROW(BuiltinSensor("hdl32"), std::invalid_argument);
    for (const auto& name : BuiltinSensorNames()) EXPECT_NO_THROW(Validate(BuiltinSensor(name)));
}

}  // namespace
}  // namespace undergrowth::sim
