// The analysis of vertical sections (paper Sec. V): one scan, or every column of a cloud.
#pragma once

#include <cstdint>
#include <vector>

#include "undergrowth/core/config.hpp"
#include "undergrowth/core/views.hpp"
#include "undergrowth/scan/column.hpp"
#include "undergrowth/scan/column_data.hpp"
#include "undergrowth/scan/ground.hpp"
#include "undergrowth/scan/scan_result.hpp"

namespace undergrowth::scan {

/// Analyses vertical sections of the terrain (paper Sec. V). Per column: the load-bearing
/// surface (V-A), its refinement and steps (V-C), vegetation by shadow and penetration (V-B),
/// negative obstacles and roughness (V-C), clustering with compatibility rules (V-D) and the
/// rating. Input points are in the gravity-aligned vehicle frame (DESIGN.md); NaN or infinite
/// points, points beyond scan.max_range, nearer than scan.min_range or above the vehicle
/// footprint come back UNKNOWN and are otherwise ignored.
///
/// An analyzer keeps scratch buffers between calls, so repeated calls do not allocate; it is
/// therefore not safe to share one analyzer between threads (make one per thread).
class ScanAnalyzer {
public:
    /// A frame of at least this many columns is a ring scanner's (ColumnData::ring_frame): a
    /// panned line scanner's vertical scans come one at a time, or a few binned together.
    static constexpr std::size_t kRingColumns = 8;

    /// Throws std::invalid_argument naming the first invalid field.
    explicit ScanAnalyzer(const Config& config);

    const Config& config() const { return config_; }

    /// One vertical scan: all points lie in one column whose direction is the principal
    /// horizontal direction of the points around the sensor foot. `sensor` [m] is the scanner
    /// origin. Throws std::invalid_argument if it is not finite.
    void AnalyzeScan(const PointsView& points, const Vec3& sensor, ScanResult* out);

    /// Many columns: `columns` gives each point's column id (organised clouds); nullptr bins
    /// the points by azimuth around the sensor, scan.azimuth_bin_deg wide, with bin k centred
    /// at azimuth -180 deg + (k + 0.5) * width. Throws std::invalid_argument if `sensor` is not
    /// finite or `columns` has a different length than `points`.
    void AnalyzeCloud(const PointsView& points, const Vec3& sensor, const ColumnsView* columns,
                      ScanResult* out);

    ScanResult AnalyzeScan(const PointsView& points, const Vec3& sensor);
    ScanResult AnalyzeCloud(const PointsView& points, const Vec3& sensor,
                            const ColumnsView* columns = nullptr);

    /// The plane the footprint stands on, in the frame the points come in: z = slope_x * x +
    /// slope_y * y through the origin (the vehicle's ground point). The ground reference gr_0
    /// beneath the front of the footprint lies on it. Default level (0, 0): the points come in
    /// the vehicle frame, or the vehicle stands level. The Pipeline sets it from the vehicle's
    /// roll and pitch for every frame: on a slope, the ground under the bumper of a vehicle
    /// pitched up 10 degrees lies 0.07 m above its origin (RAVON), which the rise to the first
    /// ground return would otherwise add to a step's height. The plane comes from the wheels'
    /// contacts, which a wheel on a rock or over a step's edge tilts as much as a slope does:
    /// gr_0 follows it within the ground band (scan.ground_band, 0.1 m) of the origin's
    /// height. Throws std::invalid_argument if either slope is not finite.
    void SetFootprintPlane(double slope_x, double slope_y);

    /// Number of azimuth bins of an unorganised cloud.
    std::int32_t AzimuthBins() const { return azimuth_bins_; }

private:
    struct Gathered {  // one usable point, relative to the sensor foot
        float dx, dy, z;
        std::int32_t index;
        std::int32_t key;
    };
    struct Sorted {
        PlanePoint p;
        std::int32_t index;
    };
    enum class DirectionFrom { kPoints, kBinCentre };

    void Gather(const PointsView& points, const Vec3& sensor, const ColumnsView* columns,
                bool single_column, ScanResult* out);
    void AnalyzeColumn(const Gathered* begin, const Gathered* end, const Vec3& sensor,
                       DirectionFrom how, ScanResult* out);

    Config config_;
    AnalysisParams params_;
    std::int32_t azimuth_bins_ = 720;

    // Scratch, reused between calls.
    std::vector<Gathered> gathered_;  // the usable points (AnalyzeScan)
    std::vector<Gathered> staged_;    // the usable points in input order (AnalyzeCloud)
    std::vector<Gathered> grouped_;   // by column key (AnalyzeCloud)
    std::vector<std::size_t> count_;
    std::vector<std::size_t> group_begin_;
    std::vector<Sorted> sorted_;
    std::vector<Sorted> sort_scratch_;
    std::vector<float> arrival_elevation_;  // the column's elevations in arrival order
    std::vector<double> dx_;
    std::vector<double> dy_;
    std::vector<std::int32_t> reps_;
    RepresentativeScratch rep_scratch_;
    ColumnData col_;
    std::int32_t next_cluster_ = 0;
    bool ring_frame_ = false;  // ColumnData::ring_frame
    double plane_x_ = 0.0;     // SetFootprintPlane
    double plane_y_ = 0.0;
};

}  // namespace undergrowth::scan
