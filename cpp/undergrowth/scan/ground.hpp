// Load-bearing surface of one column (paper Sec. V-A, Equation set 1-2, Fig. 2-3).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "undergrowth/core/types.hpp"

namespace undergrowth::scan {

/// Parameters of the representative search (Eq. 1).
struct RepresentativeSearch {
    double d_min = 0.2;      ///< [m] search distance.
    double tan_climb = 1.0;  ///< tan(alpha_max): the climbing limit as rise over run.
    double lookahead = 1.0;  ///< [m] reach of the undercut test (see ExtractRepresentatives).
    double gap_rise = 0.3;   ///< [m] rise always allowed across a stretch with no return.
    double gap_climb = 0.2617993877991494;  ///< [rad] steeper than the surface so far, beyond.
    /// [m] the gap rule judges only points higher than this (the sensor's height: points hit
    /// by rising beams); -inf: every point.
    double gap_above = -std::numeric_limits<double>::infinity();
};

/// Ground representatives gr_1..gr_K by Equation set 1-2, starting from gr_0.
///
/// `points` must be sorted ascending by s. Appends to `reps` the indices into `points` of the
/// representatives, in order of strictly increasing s. With gr_i the current representative:
///   M_i = {p : p.s > gr_i.s and |atan((p.z - gr_i.z) / (p.s - gr_i.s))| < alpha_max}
///   C_i = {p in M_i : p.s <= gr_i.s + d_min}, or, when that is empty,
///         {p in M_i : p.s <= s_min(M_i) + d_min} (the window slides to the nearest point of
///         M_i; Eq. 1 takes that point alone, which rides on grass tops after a shadow)
///   gr_{i+1} = whichever of the least-slope and the lowest point of C_i lies farther in s.
/// (The paper prints tan where atan is meant; comparing rise over run is equivalent.)
/// Beyond the paper, a chosen gr_{i+1} is replaced by a point q of M_i up to `lookahead` ahead
/// of it when q lies lower than gr_{i+1} by more than alpha_max allows over their distance:
/// that return passed beneath or through gr_{i+1}, which is therefore vegetation, not ground.
/// Also beyond the paper: after an empty window (a shadow or a gap between beams) the surface
/// may rise to a point above gap_above (one hit by a rising beam) by gap_rise plus its run
/// times tan(a + gap_climb), a the slope of the last segment (0 if falling), no more: what
/// lies higher beyond a shadow is the structure that cast it or something above (a canopy's
/// underside behind its trunk), not ground the 45 degree cone would let the surface climb
/// onto. Points below the sensor are left to the cone: sparse beams leave long gaps on any
/// hill, and only overhead structure is met by rising beams that often.
/// Cost: the window of each representative is scanned once, and a forward search past an empty
/// window never revisits the points it skips, so the search is linear in the number of points
/// times the (small) number of points per d_min window.
/// `scratch` (optional) keeps the search's buffers between calls.
struct RepresentativeScratch {
    std::vector<double> key;
    std::vector<std::int32_t> lower;
};
void ExtractRepresentatives(const PlanePoint* points, std::size_t n, PlanePoint gr0,
                            const RepresentativeSearch& search, std::vector<std::int32_t>* reps,
                            RepresentativeScratch* scratch = nullptr);

/// Beyond the paper: removes from `reps` (indices into `points`, ascending in s) every
/// representative that a beam passed beneath. Each return q of a vertical scan was reached by a
/// straight beam from the sensor at (0, sensor_z); a load-bearing point r cannot lie above such
/// a beam to a return farther along s, since the beam would have met the ground at r. When the
/// lowest line of sight to the returns beyond r passes more than `tolerance` [m] below r at
/// r's s, r floats over free space: the underside of a canopy, or a branch, that the search
/// stepped onto across a shadow. Real ground, ledges and rock tops are never undercut that
/// way: whatever is seen beyond them is seen over them. Linear: the lowest line of sight beyond
/// each point is a suffix minimum of (q.z - sensor_z) / q.s. `points` ascend in s too.
void DropFloatingRepresentatives(const PlanePoint* points, std::size_t n, float sensor_z,
                                 float tolerance, std::vector<std::int32_t>* reps);

/// Thresholds of the five classes (Fig. 3), as heights over the load-bearing surface.
struct ClassBands {
    float ground_band = 0.1F;    ///< [m] |d| <= band: GROUND; d < -band: BENEATH_GROUND.
    float near_max = 0.3F;       ///< [m] band < d <= near_max: NEAR_GROUND.
    float sky_min = 2.0F;        ///< [m] near_max < d <= sky_min: FAR_GROUND; above: SKY.
    float extrapolation = 1.0F;  ///< [m] validity of the surface beyond its end nodes.
};

/// Class of a point at height `d` [m] over the surface (d finite). Inline: ClassifyColumn
/// calls it for every point, more than once per column.
inline PointClass ClassOfHeight(float d, const ClassBands& bands) {
    if (d < -bands.ground_band) return PointClass::kBeneathGround;
    if (d <= bands.ground_band) return PointClass::kGround;
    if (d <= bands.near_max) return PointClass::kNearGround;
    if (d <= bands.sky_min) return PointClass::kFarGround;
    return PointClass::kSky;
}

/// The surface as a polyline through gr_0 and the representatives, strictly increasing in s.
/// Before the first node the surface is level with gr_0 (the wheels' contact plane); past the
/// last node it continues the last segment. Both extensions hold for `extrapolation` metres.
/// Each node remembers the index of the column point it came from (-1 for gr_0).
class GroundProfile {
public:
    void Reset(PlanePoint gr0);
    void Append(PlanePoint node, std::int32_t point);
    /// Append(points[r], r) for every r of `reps`, in order.
    void AppendAll(const PlanePoint* points, const std::vector<std::int32_t>& reps);
    /// Inserts a node at its place in s; false (and no change) if a node has the same s.
    bool Insert(PlanePoint node, std::int32_t point);
    /// Removes nodes [first, last).
    void Erase(std::size_t first, std::size_t last);

    const std::vector<PlanePoint>& Nodes() const { return nodes_; }
    const std::vector<std::int32_t>& NodePoints() const { return points_; }
    std::size_t size() const { return nodes_.size(); }

    /// Height of the surface [m] at s [m]; NaN where the surface is not known.
    float HeightAt(float s, float extrapolation) const;
    /// Index k of the segment [k, k + 1] holding s (0 before the first node, size() - 2 past
    /// the last); requires size() >= 2.
    std::size_t SegmentAt(float s) const;
    /// Rise over run of the surface at s (0 where it is a single node).
    float SlopeAt(float s) const;
    /// SlopeAt(points[i].s) for n points sorted by s, by one sweep along the nodes; given
    /// `only`, just where only[i] is GROUND (the rest of `slope` is left as it was).
    void SlopesAlong(const PlanePoint* points, std::size_t n, float* slope,
                     const PointClass* only = nullptr) const;

private:
    std::vector<PlanePoint> nodes_;
    std::vector<std::int32_t> points_;
};

/// Labels sorted `points` against `profile`: writes the height over the surface (NaN where
/// unknown) and the class (UNKNOWN where the height is unknown).
void ClassifyColumn(const PlanePoint* points, std::size_t n, const GroundProfile& profile,
                    const ClassBands& bands, float* ground_distance, PointClass* label);

}  // namespace undergrowth::scan
