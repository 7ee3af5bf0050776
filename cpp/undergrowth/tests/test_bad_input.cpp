// The bad-input table of docs/reliability.md, C++ side: every row either throws
// std::invalid_argument naming what is wrong, or gives the defined result, and never leaves a
// half-updated map behind.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "map_helpers.hpp"
#include "undergrowth/core/limits.hpp"
#include "undergrowth/core/pose.hpp"
#include "undergrowth/memory/layers.hpp"
#include "undergrowth/pipeline/pipeline.hpp"
#include "undergrowth/scan/scan_analyzer.hpp"
#include "undergrowth/sensors/sector_map.hpp"

namespace undergrowth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A small flat patch of ground in front of the vehicle (gravity-aligned vehicle frame).
std::vector<double> Patch(int n = 400) {
    std::vector<double> xyz;
    for (int i = 0; i < n; ++i) {
        const double a = -1.0 + 2.0 * (i % 20) / 19.0;
        const double r = 2.0 + 0.4 * (i / 20);
        xyz.insert(xyz.end(), {0.5 + r * std::cos(a), r * std::sin(a), 0.0});
    }
    return xyz;
}

std::string ThrowMessage(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

std::vector<float> MapLayer(const memory::GridMap& m, const char* name) {
    std::vector<float> out(static_cast<std::size_t>(m.Size()) * m.Size());
    memory::Layer(m, name, out.data());
    return out;
}

bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

const Vec3 kSensor{0.5, 0.0, 1.4};

// ---- ScanAnalyzer -------------------------------------------------------------------------

TEST(BadInput, EmptyInputGivesEmptyResults) {
    scan::ScanAnalyzer a{Config()};
    const scan::ScanResult scan = a.AnalyzeScan(PointsView{}, kSensor);
    const scan::ScanResult cloud = a.AnalyzeCloud(PointsView{}, kSensor, nullptr);
    EXPECT_EQ(scan.size(), 0U);
    EXPECT_EQ(cloud.size(), 0U);
    EXPECT_TRUE(cloud.ground.empty());
}

TEST(BadInput, OnePointIsJudgedAlone) {
    scan::ScanAnalyzer a{Config()};
    const double p[] = {3.0, 0.0, 0.0};
    const scan::ScanResult r = a.AnalyzeCloud(PointsView::Of(p, 1), kSensor, nullptr);
    ASSERT_EQ(r.size(), 1U);
    EXPECT_LE(r.label[0], static_cast<std::uint8_t>(PointClass::kSky));
}

TEST(BadInput, NonFiniteAndFarPointsComeBackUnknown) {
    scan::ScanAnalyzer a{Config()};
    std::vector<double> xyz = Patch();
    const std::vector<std::array<double, 3>> bad = {
        {kNaN, 0, 0}, {kInf, 1, 1}, {0, 0, -kInf}, {1e9, 1e9, 1e9}, {3.0, 0.0, 1e300}};
    for (const auto& b : bad) xyz.insert(xyz.end(), b.begin(), b.end());
    const std::size_t n = xyz.size() / 3;
    const scan::ScanResult r = a.AnalyzeCloud(PointsView::Of(xyz.data(), n), kSensor, nullptr);
    for (std::size_t i = n - bad.size(); i < n; ++i) {
        EXPECT_EQ(r.label[i], static_cast<std::uint8_t>(PointClass::kUnknown)) << i;
        EXPECT_EQ(r.column[i], -1) << i;
        EXPECT_TRUE(std::isnan(r.ground_distance[i])) << i;
    }
    std::size_t ground = 0;
    for (std::size_t i = 0; i + bad.size() < n; ++i) ground += r.label[i] == 1;
    EXPECT_GT(ground, n / 2);  // the good points are still judged
}

TEST(BadInput, SensorMustBeFiniteAndNear) {
    scan::ScanAnalyzer a{Config()};
    const std::vector<double> xyz = Patch();
    const PointsView v = PointsView::Of(xyz.data(), xyz.size() / 3);
    EXPECT_NE(ThrowMessage([&] { a.AnalyzeScan(v, {kNaN, 0, 1}); }).find("sensor: must be finite"),
              std::string::npos);
    EXPECT_NE(ThrowMessage([&] { a.AnalyzeCloud(v, {1e9, 0, 1}, nullptr); }).find("beyond"),
              std::string::npos);
}

TEST(BadInput, DuplicatedPointsAreJudgedAlike) {
    scan::ScanAnalyzer a{Config()};
    std::vector<double> xyz;
    for (int i = 0; i < 1000; ++i) xyz.insert(xyz.end(), {3.0, 0.0, 0.0});
    const scan::ScanResult r = a.AnalyzeScan(PointsView::Of(xyz.data(), 1000), kSensor);
    for (std::size_t i = 1; i < r.size(); ++i) EXPECT_EQ(r.label[i], r.label[0]);
}

TEST(BadInput, StridedAndReversedViewsReadTheSamePoints) {
    scan::ScanAnalyzer a{Config()};
    const std::vector<double> xyz = Patch();
    const std::size_t n = xyz.size() / 3;
    const scan::ScanResult ref = a.AnalyzeCloud(PointsView::Of(xyz.data(), n), kSensor, nullptr);
    // Column-major copy: strides (1, n).
    std::vector<double> fortran(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) fortran[k * n + i] = xyz[3 * i + k];
    }
    PointsView f{nullptr, fortran.data(), n, 1, static_cast<std::int64_t>(n)};
    const scan::ScanResult rf = a.AnalyzeCloud(f, kSensor, nullptr);
    EXPECT_EQ(rf.label, ref.label);
    // Negative row stride: the same points backwards.
    PointsView back{nullptr, xyz.data() + 3 * (n - 1), n, -3, 1};
    const scan::ScanResult rb = a.AnalyzeCloud(back, kSensor, nullptr);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(rb.label[n - 1 - i], ref.label[i]);
}

TEST(BadInput, ExtremeColumnIdsAndMismatchedColumns) {
    scan::ScanAnalyzer a{Config()};
    const std::vector<double> xyz = Patch();
    const std::size_t n = xyz.size() / 3;
    std::vector<std::int32_t> ids(n);
    for (std::size_t i = 0; i < n; ++i) {
        ids[i] = i % 2 ? std::numeric_limits<std::int32_t>::max()
                       : std::numeric_limits<std::int32_t>::min();
    }
    ColumnsView cols{ids.data(), n, 1};
    const scan::ScanResult r = a.AnalyzeCloud(PointsView::Of(xyz.data(), n), kSensor, &cols);
    EXPECT_EQ(r.size(), n);
    ColumnsView short_cols{ids.data(), n - 1, 1};
    EXPECT_NE(ThrowMessage([&] {
                  a.AnalyzeCloud(PointsView::Of(xyz.data(), n), kSensor, &short_cols);
              }).find("column: expected one id per point"),
              std::string::npos);
}

// ---- Pipeline ------------------------------------------------------------------------------

std::array<double, 16> Identity() { return Pose{}.Matrix(); }

TEST(BadInput, PipelineRejectsBadPosesAndLeavesTheMapAlone) {
    Pipeline p{Config()};
    const std::vector<double> pts = {3.0, 0.0, -1.4, 4.0, 0.5, -1.4};
    scan::ScanResult out;
    p.Process(PointsView::Of(pts.data(), 2), Identity().data(), nullptr, nullptr, 0.0, &out,
              nullptr);
    const std::vector<float> before = MapLayer(p.Map(), "elevation");
    auto bad = [&](std::array<double, 16> m, const char* what) {
        const std::string msg = ThrowMessage([&] {
            p.Process(PointsView::Of(pts.data(), 2), m.data(), nullptr, nullptr, 1.0, &out,
                      nullptr);
        });
        EXPECT_NE(msg.find(what), std::string::npos) << msg;
    };
    std::array<double, 16> m = Identity();
    m[5] = kNaN;
    bad(m, "must be finite");
    m = Identity();
    m[0] = 2.0;  // a scale
    bad(m, "not orthonormal");
    m = Identity();
    m[0] = -1.0;  // a reflection
    bad(m, "reflection");
    m = Identity();
    m[1] = 0.3;  // a shear
    bad(m, "not orthonormal");
    m = Identity();
    m[3] = 1e9;
    bad(m, "beyond");
    EXPECT_THROW(p.Process(PointsView::Of(pts.data(), 2), Identity().data(), nullptr, nullptr, kNaN,
                           &out, nullptr),
                 std::invalid_argument);
    EXPECT_TRUE(SameBits(before, MapLayer(p.Map(), "elevation")));
}

TEST(BadInput, PipelineRejectsASensorBeyondTheWorldBeforeChangingAnything) {
    Config c;
    c.mount.x = 6e4;
    Pipeline p{c};
    std::array<double, 16> m = Identity();
    m[3] = 9e4;
    const double pt[] = {3.0, 0.0, -1.4};
    scan::ScanResult out;
    EXPECT_THROW(p.Process(PointsView::Of(pt, 1), m.data(), nullptr, nullptr, 0.0, &out, nullptr),
                 std::invalid_argument);
    EXPECT_FALSE(p.Map().Placed());
}

TEST(BadInput, TimestampsGoingBackwardsAreStoredAsGiven) {
    Pipeline p{Config()};
    std::vector<double> pts;
    for (int i = 0; i < 50; ++i) pts.insert(pts.end(), {2.0 + 0.1 * i, 0.0, -1.4});
    scan::ScanResult out;
    for (double stamp : {10.0, 5.0, -3.0}) {
        p.Process(PointsView::Of(pts.data(), 50), Identity().data(), nullptr, nullptr, stamp, &out,
                  nullptr);
    }
    for (float v : MapLayer(p.Map(), "elevation")) EXPECT_FALSE(std::isinf(v));
}

TEST(BadInput, HugeSensorFrameCoordinatesNeverReachTheMap) {
    Pipeline p{Config()};
    std::vector<double> pts;
    for (int i = 0; i < 50; ++i) pts.insert(pts.end(), {2.0 + 0.1 * i, 0.0, -1.4});
    pts.insert(pts.end(), {1e300, 0.0, 0.0, 3.0, 0.0, 1e300, 1e6, 1e6, 1e6});
    scan::ScanResult out;
    p.Process(PointsView::Of(pts.data(), pts.size() / 3), Identity().data(), nullptr, nullptr, 0.0,
              &out, nullptr);
    for (std::size_t i = 50; i < out.size(); ++i) EXPECT_EQ(out.label[i], 0) << i;
    for (const char* layer : {"elevation", "top", "rating"}) {
        for (float v : MapLayer(p.Map(), layer)) EXPECT_FALSE(std::isinf(v)) << layer;
    }
}

// ---- GridMap -------------------------------------------------------------------------------

TEST(BadInput, RecentreRejectsNonFiniteAndFarPositions) {
    memory::GridMap m{Config()};
    m.Recentre(1.0, 2.0);
    const double ox = m.Origin().x;
    for (double x : {kNaN, kInf, 1e12, -1e300}) {
        EXPECT_NE(ThrowMessage([&] { m.Recentre(x, 0.0); }).find("recentre"), std::string::npos);
    }
    EXPECT_EQ(m.Origin().x, ox);
    memory::Index idx;
    EXPECT_FALSE(m.IndexOf(kNaN, 0.0, &idx));
    EXPECT_FALSE(m.IndexOf(1e300, -1e300, &idx));
}

TEST(BadInput, InsertRejectsBadEnumsBeforeWritingAnything) {
    memory::GridMap m{Config()};
    m.Recentre(0.0, 0.0);
    testing::FrameBuilder f;
    f.Ground(1.0, 1.0).Ground(1.2, 1.0);
    f.Add(1.4, 1.0, 0.5, PointClass::kFarGround, Obstacle::kTactile, -1, 0.5);
    f.obstacle[2] = 42;
    EXPECT_NE(ThrowMessage([&] { m.Insert(f.Frame()); }).find("point 2"), std::string::npos);
    f.obstacle[2] = 2;
    f.label[0] = 9;
    EXPECT_NE(ThrowMessage([&] { m.Insert(f.Frame()); }).find("point 0"), std::string::npos);
    for (float v : MapLayer(m, "known")) EXPECT_FALSE(v > 0.0F);
    f.label[0] = 1;
    f.sensor = {kNaN, 0, 0};
    EXPECT_THROW(m.Insert(f.Frame()), std::invalid_argument);
    f.sensor = {0, 0, 1.4};
    f.stamp = kInf;
    EXPECT_THROW(m.Insert(f.Frame()), std::invalid_argument);
}

TEST(BadInput, InsertSkipsPointsItCannotUse) {
    memory::GridMap m{Config()};
    m.Recentre(0.0, 0.0);
    testing::FrameBuilder f;
    f.Ground(1.0, 1.0, 1e30);  // finite but absurd height
    f.Ground(1.0, 1.2, std::numeric_limits<double>::infinity());
    f.Add(1.2, 1.2, 0.5, PointClass::kFarGround, Obstacle::kTactile, -1, kNaN);  // no height
    f.Add(1.4, 1.4, 1e20, PointClass::kFarGround, Obstacle::kTactile, -1, 1e20);
    m.Insert(f.Frame());
    for (const char* layer : {"elevation", "top", "rating", "known"}) {
        for (float v : MapLayer(m, layer)) EXPECT_FALSE(std::isinf(v)) << layer;
    }
}

// ---- sector maps ---------------------------------------------------------------------------

TEST(BadInput, RegionsThatCannotBeSensorsAreNamed) {
    sensors::SectorRegion r;
    r.name = "x";
    EXPECT_EQ(sensors::CheckRegion(r), "");
    r.sector_width = 1e-9;
    EXPECT_NE(sensors::CheckRegion(r).find("sectors, at most"), std::string::npos);
    EXPECT_GE(r.Sectors(), 1);
    EXPECT_LE(r.Sectors(), sensors::kMaxSectors);
    r.sector_width = 0.1;
    r.fov = 100.0;
    EXPECT_NE(sensors::CheckRegion(r).find("fov over 360"), std::string::npos);
    r.fov = 1.0;
    r.range = kNaN;
    EXPECT_NE(sensors::CheckRegion(r).find("non-finite"), std::string::npos);
    sensors::SectorRegion c;
    c.name = "box";
    c.kind = sensors::SectorKind::kCartesian;
    c.nx = 100000;
    c.ny = 100000;  // nx * ny overflows an int
    EXPECT_NE(sensors::CheckRegion(c).find("sectors, at most"), std::string::npos);
    EXPECT_EQ(c.Sectors(), sensors::kMaxSectors);
    c.nx = -1;
    EXPECT_NE(sensors::CheckRegion(c).find("empty extent"), std::string::npos);
    Pipeline p{Config()};
    EXPECT_THROW(p.SetRegions({c}), std::invalid_argument);
    EXPECT_EQ(p.Regions().size(), sensors::DefaultRegions(Config()).size());
}

// ---- Config --------------------------------------------------------------------------------

TEST(BadInput, ConfigThatWouldExhaustMemoryIsRejected) {
    Config c;
    c.map.voxel_size = 1e-9;
    const std::vector<std::string> errors = Validate(c);
    ASSERT_FALSE(errors.empty());
    EXPECT_NE(errors.front().find("map.voxel_size"), std::string::npos);
    EXPECT_THROW(memory::GridMap{c}, std::invalid_argument);
    Config big;
    big.map.voxel_size = 1e-3;  // 2000 voxels per field
    EXPECT_FALSE(Validate(big).empty());
    Config nan;
    nan.vehicle.height = kNaN;
    EXPECT_NE(Validate(nan).front().find("vehicle.height"), std::string::npos);
}

}  // namespace
}  // namespace undergrowth

namespace undergrowth {
namespace {

// ---- long runs -----------------------------------------------------------------------------

TEST(LongRun, ObjectIdsStayBoundedAndGroupsSurviveCompaction) {
    Config c;
    c.map.size = 20.0;  // 100 x 100 fields: compaction after ~84,000 ids
    memory::GridMap m{c};
    m.Recentre(0.0, 0.0);
    std::size_t most = 0;
    for (int frame = 0; frame < 400; ++frame) {
        testing::FrameBuilder f;
        f.stamp = frame;
        // 400 lone obstacle returns in distinct fields: 400 fresh object ids a frame ...
        for (int i = 0; i < 400; ++i) {
            f.Ground(-9.9 + 0.2 * (i % 20), -9.9 + 0.2 * (i / 20));
            f.Object(-9.9 + 0.2 * (i % 20), -9.9 + 0.2 * (i / 20), 0.5, Obstacle::kTactile, -1);
        }
        // ... and one cluster over two fields of one element, seen again every frame.
        f.Object(4.1, 4.1, 0.5, Obstacle::kTactile, 7).Object(4.3, 4.1, 0.5, Obstacle::kTactile, 7);
        f.Object(6.1, 6.1, 0.5, Obstacle::kTactile, -1);
        m.Insert(f.Frame());
        most = std::max(most, m.ObjectIds());
    }
    EXPECT_LE(most, 2U * memory::kSlots * 100U * 100U + 4096U + 1000U);
    EXPECT_EQ(testing::SummaryAt(m, 4.1, 4.1).object, testing::SummaryAt(m, 4.3, 4.1).object);
    EXPECT_NE(testing::SummaryAt(m, 4.1, 4.1).object, testing::SummaryAt(m, 6.1, 6.1).object);
    EXPECT_GE(testing::SummaryAt(m, 4.1, 4.1).object, 0);
}

}  // namespace
}  // namespace undergrowth
