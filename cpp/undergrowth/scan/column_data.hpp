// One column during analysis: its points sorted by s and what every stage found out about them.
// Internal to the scan stage; the public result is ScanResult.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "undergrowth/core/config.hpp"
#include "undergrowth/core/types.hpp"
#include "undergrowth/scan/ground.hpp"
#include "undergrowth/scan/scan_result.hpp"

namespace undergrowth::scan {

/// A clustering neighbourhood: an ellipse in (s, z), see RadiusOf (dbscan.hpp).
struct Radius {
    float eps = 0.0F;  ///< [m] across the column
    float s = 0.0F;    ///< [m] along the column
};

/// The configuration as the stages use it: derived once, in the units of the hot loops.
struct AnalysisParams {
    ClassBands bands;
    RepresentativeSearch search;
    float tan_climb = 1.0F;
    float tan_descent = 1.0F;
    float max_step = 0.3F;         ///< [m]
    float floating_margin = 1.0F;  ///< [m] see DropFloatingRepresentatives
    float negative_length = 0.4F;  ///< [m] half the wheel diameter (paper Sec. V-C: d_neg)
    float clearance = 0.3F;        ///< [m]
    float bumper_top = 0.6F;       ///< [m]
    float vehicle_height = 2.0F;   ///< [m]
    float max_range = 20.0F;       ///< [m]
    float window_length = 2.4F;    ///< [m] roughness window: one vehicle length
    float window_stride = 1.2F;    ///< [m]
    float ledge_length = 2.4F;     ///< [m]
    float tan_step_face = 1.73F;   ///< steepness of a step's face
    /// tan of terrain.hole_depression_deg (12): a gap's edge seen shallower needs its far side
    float tan_hole_depression = 0.2126F;
    float beam_spacing = 0.0F;      ///< [rad] 0: estimate per column
    float shadow_tolerance = 1.0F;  ///< [beam gaps]
    float flexible_share = 0.5F;
    float permeability_min = 0.15F;
    float eps_min = 0.2F;  ///< [m]
    float eps_per_metre = 0.02F;
    float eps_beams = 2.5F;
    int min_points = 2;
    float trunk_reach = 0.3F;  ///< [m]
    float trunk_from = 1.0F;   ///< [m] half the vehicle's height: a tree's returns above are trunk
    float bush_top = 2.3F;     ///< [m] flexible structure topping out below this is a bush (0: off)
    float roughness_ref = 0.1F;  ///< [m]

    static AnalysisParams From(const Config& c);
};

/// Flags the stages set on points (bit set).
enum PointFlag : std::uint8_t {
    kFlagSolid = 1U << 0U,     ///< V-B: its shadow proves a solid taller than the clearance.
    kFlagCompact = 1U << 1U,   ///< V-B: complete but short shadow: a small solid.
    kFlagFlexible = 1U << 2U,  ///< V-B: beams reached the ground inside its would-be shadow.
    kFlagNegative = 1U << 3U,  ///< V-C: part of a negative obstacle.
    kFlagStep = 1U << 4U,      ///< V-C: face of a step beyond the climbing capability.
    kFlagOccluder = 1U << 5U,  ///< V-C: was surface on top of an object with a shadow behind.
};

// (Each a range of consecutive class values, tested by one unsigned comparison: GCC tests
// the equalities one by one, in the hot loops of several stages.)
/// GROUND or BENEATH_GROUND.
inline bool IsGroundLevelClass(PointClass c) {
    static_assert(static_cast<int>(PointClass::kBeneathGround) ==
                  static_cast<int>(PointClass::kGround) + 1);
    return static_cast<unsigned>(c) - static_cast<unsigned>(PointClass::kGround) < 2U;
}
/// NEAR_GROUND, FAR_GROUND or SKY.
inline bool IsAboveClass(PointClass c) {
    static_assert(
        static_cast<int>(PointClass::kFarGround) == static_cast<int>(PointClass::kNearGround) + 1 &&
        static_cast<int>(PointClass::kSky) == static_cast<int>(PointClass::kNearGround) + 2);
    return static_cast<unsigned>(c) - static_cast<unsigned>(PointClass::kNearGround) < 3U;
}

/// One column, sorted ascending by s.
struct ColumnData {
    float sensor_z = 0.0F;      ///< [m] sensor height, gravity-aligned vehicle frame.
    float beam_spacing = 0.0F;  ///< [rad] elevation step between neighbouring beams.

    std::vector<PlanePoint> p;
    std::vector<float> elevation;  ///< [rad] of each point seen from the sensor (0: level).
    std::vector<float> height;     ///< [m] over the surface; NaN where unknown.
    std::vector<PointClass> cls;
    std::vector<std::uint8_t> flags;
    std::vector<float> roughness;  ///< [m^2] variance of the window(s) over a ground point.
    std::vector<std::int32_t> cluster;
    std::vector<Obstacle> obstacle;
    std::vector<float> rating;
    GroundProfile profile;
    std::vector<RoughnessWindow> windows;
    float top_elevation = 0.0F;  ///< [rad] the highest return's, by ResetPerPoint
    /// One of a ring scanner's columns (a frame of at least ScanAnalyzer::kRingColumns of
    /// them), not a single vertical scan; set by the analyzer.
    bool ring_frame = false;
    std::vector<float> scratch;         ///< reused by stages
    std::vector<float> sort_scratch;    ///< reused by the radix sorts
    std::vector<float> beam_elevation;  ///< [rad] distinct return elevations, ascending
    std::vector<float> beam_gap;        ///< [rad] local spacing at each of them
    /// Index of beam_elevation, lower_bound of each bin's start: SpacingAt's start guess. Built
    /// by IndexBeams, or by SpacingAt itself once a column has asked it kIndexAfter times (a
    /// cache, so mutable: the table changes no answer, and most columns ask too rarely to pay
    /// for it); SpacingAt ignores it unless it was built for the current beams.
    mutable std::vector<std::uint32_t> beam_lut;
    mutable float beam_lut_e0 = 0.0F;
    mutable float beam_lut_scale = 0.0F;        ///< [1/rad] bins per radian
    mutable std::size_t beam_lut_for = 0;       ///< beam_elevation.size() when it was built
    mutable std::uint32_t spacing_queries = 0;  ///< SpacingAt's searches since EstimateBeamSpacing
    static constexpr std::uint32_t kIndexAfter = 128;
    std::vector<std::uint32_t> index_scratch;  ///< reused by stages
    std::vector<std::uint32_t> queue_scratch;
    std::vector<std::uint32_t> neighbour_scratch;
    /// The GROUND points' indices, ascending, while ground_listed (see ListGround).
    std::vector<std::uint32_t> ground_scratch;
    /// Whether ground_scratch lists the GROUND points of cls as it is. ResetPerPoint and
    /// Classify clear it; anything else that changes cls must clear it too.
    bool ground_listed = false;
    std::vector<std::uint8_t> byte_scratch;
    std::vector<Radius> radius;  ///< per point, set by RangeDbscan
    /// The points' indices in the order the sensor delivered them (set by the caller after
    /// ResetPerPoint, which empties it; empty where not known). A ring scanner delivers a
    /// column beam by beam: nearly ordered by elevation, so sorting by it costs about a pass.
    std::vector<std::uint32_t> arrival;
    std::vector<std::uint32_t> member_scratch;  ///< reused by RangeDbscan
    std::vector<std::uint64_t> key_scratch;     ///< reused by RangeDbscan
    std::vector<std::uint64_t> key_sort_scratch;
    std::vector<float> slope;  ///< the surface's rise over run at GROUND points (RatePoints)

    std::size_t size() const { return p.size(); }
    /// Sizes the per-point vectors for p.size() points, clears their contents and computes the
    /// elevations (sensor_z must be set), or takes them from `elevations` (p.size() values,
    /// FastAtan2(p[i].z - sensor_z, p[i].s) computed by the caller; they may already be in
    /// place: elevations == elevation.data(), sized).
    void ResetPerPoint(const float* elevations = nullptr);
    /// As ResetPerPoint(elevations) with their highest value, std::max over i = 0..n-1,
    /// given: a caller that writes the elevations in a pass of its own takes the maximum
    /// there, and spares the pass over them that finds it.
    void ResetPerPoint(const float* elevations, float top);
    /// Recomputes height and class of every point from the profile (flags stay).
    void Classify(const ClassBands& bands);
    /// The GROUND points' indices, ascending (ground_scratch): built on the first call after
    /// cls changed, then kept, so ComputeRoughness and the cluster contacts after it share one
    /// pass over the classes.
    const std::vector<std::uint32_t>& ListGround();

    /// Elevation angle [rad] of point i seen from the sensor (0: horizontal, negative: down).
    float Elevation(std::size_t i) const { return elevation[i]; }
    /// [m] sensor height over the surface at s; NaN where the surface is unknown.
    float SensorHeightOver(float s, float extrapolation) const;
    /// [m] gap that neighbouring beams leave on level bare ground at distance s with the
    /// sensor `h` [m] above it: h / tan(atan(h / s) - beam_spacing) - s. Infinite when the
    /// next beam no longer reaches the ground.
    float BareGap(float s, float h) const;
    /// [m] the same gap before s: s - h / tan(atan(h / s) + beam_spacing).
    float BareGapBefore(float s, float h) const;
    /// [rad] the beams' spacing near elevation e: from the column's own returns when it was
    /// estimated (HDL-64 columns mix 1/3 and 1/2 degree), else the configured beam_spacing.
    float SpacingAt(float elevation) const;
    /// Builds beam_lut for beam_elevation (two bins per beam), so SpacingAt costs a
    /// table look-up and a step or two instead of a binary search.
    void IndexBeams() const;
    /// True when the ground around ground-level point i, from `before` [m] behind it to `after`
    /// [m] ahead (and up to the nearest returns beyond), was seen as densely as bare ground
    /// allows: no gap between neighbouring ground-level returns exceeds `beams` bare-ground beam
    /// gaps plus `slack` [m]. A surface riding on opaque grass tops fails this.
    bool SurfaceSeen(std::size_t i, float before, float after, float beams, float slack) const;
    bool IsGroundLevel(std::size_t i) const { return IsGroundLevelClass(cls[i]); }
    bool IsAbove(std::size_t i) const { return IsAboveClass(cls[i]); }
};

/// SpacingAt for elevations that ascend from call to call (a column's points in order of
/// elevation): the same values by one sweep along the beams instead of a look-up per call.
class SpacingSweep {
public:
    explicit SpacingSweep(const ColumnData& col) : col_(col) {}
    float At(float elevation) {
        const std::vector<float>& beams = col_.beam_elevation;
        if (beams.empty()) return col_.beam_spacing;
        while (next_ < beams.size() && beams[next_] < elevation) ++next_;  // lower_bound
        std::size_t k = next_;
        if (k == beams.size() || (k > 0 && elevation - beams[k - 1] < beams[k] - elevation)) {
            --k;
        }
        return col_.beam_gap[k];
    }

private:
    const ColumnData& col_;
    std::size_t next_ = 0;  // std::lower_bound of the last elevation asked
};

/// Median elevation step between the column's returns [rad], ignoring near-equal elevations
/// (several firings of one beam in an azimuth bin); `fallback` when fewer than 3 steps exist.
/// Also fills the column's table of local spacings (see SpacingAt). `arrival`, if given, holds
/// the same elevations as col->elevation in the order the sensor delivered them (any order is
/// correct; a nearly monotonic one, a ring scanner's column, is sorted in about one pass).
float EstimateBeamSpacing(ColumnData* col, float fallback, const float* arrival = nullptr);

}  // namespace undergrowth::scan
