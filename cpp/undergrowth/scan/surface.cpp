#include "undergrowth/scan/surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace undergrowth::scan {
namespace {

// 1. Inserts reachable beneath-ground returns as nodes, in ascending s; true if any.
bool LowerRepair(ColumnData* col, const AnalysisParams& a) {
    bool inserted = false;
    GroundProfile& g = col->profile;
    for (std::size_t i = 0; i < col->size(); ++i) {
        if (col->cls[i] != PointClass::kBeneathGround || g.size() < 2) continue;
        const PlanePoint& q = col->p[i];
        const auto& nodes = g.Nodes();
        if (q.s <= nodes.front().s || q.s >= nodes.back().s) continue;
        const float zg = g.HeightAt(q.s, a.bands.extrapolation);
        if (!(q.z - zg < -a.bands.ground_band)) continue;  // an earlier insert lowered it
        const std::size_t k = g.SegmentAt(q.s);
        const PlanePoint lo = nodes[k];
        const PlanePoint hi = nodes[k + 1];
        if (!(q.s > lo.s && q.s < hi.s)) continue;
        if (std::abs(q.z - lo.z) < a.tan_climb * (q.s - lo.s) &&
            std::abs(hi.z - q.z) < a.tan_climb * (hi.s - q.s)) {
            inserted |= g.Insert(q, static_cast<std::int32_t>(i));
        }
    }
    return inserted;
}

// True when no return lies on the ground between nodes k and k + 1 and the gap is longer than
// the beams' spacing explains: the ground there was hidden (a shadow).
bool IsShadowGap(const ColumnData& col, std::size_t k, const AnalysisParams& a) {
    const auto& nodes = col.profile.Nodes();
    const PlanePoint& lo = nodes[k];
    const PlanePoint& hi = nodes[k + 1];
    const float h = col.sensor_z - lo.z;
    const float expected = col.BareGap(lo.s, h);
    return hi.s - lo.s > (1.0F + a.shadow_tolerance) * expected + a.search.d_min;
}

// 2. Removes raised stretches with a shadow drop behind them; returns true if any was removed.
bool RemoveObjects(ColumnData* col, const AnalysisParams& a) {
    GroundProfile& g = col->profile;
    bool removed = false;
    for (std::size_t k = 1; k + 1 < g.size(); ++k) {
        const auto& nodes = g.Nodes();
        const float level = nodes[k + 1].z;  // the ground behind the drop
        if (!(nodes[k].z - level > a.max_step) || !IsShadowGap(*col, k, a)) continue;
        std::size_t j = k;  // walk back to the base of the raised stretch
        while (j > 0 && nodes[j].z - level > a.max_step) --j;
        if (nodes[j].z - level > a.max_step) continue;  // raised up to gr_0: a drop-off
        if (nodes[k].s - nodes[j + 1].s > a.ledge_length) continue;  // a ledge, not an object
        const float s0 = nodes[j].s;
        const float s1 = nodes[k + 1].s;
        for (std::size_t i = 0; i < col->size(); ++i) {
            if (col->p[i].s > s0 && col->p[i].s < s1 && col->IsGroundLevel(i)) {
                col->flags[i] |= kFlagOccluder;
            }
        }
        g.Erase(j + 1, k + 1);
        k = j;  // continue after the bridge
        removed = true;
    }
    return removed;
}

}  // namespace

namespace {

// The returns of a rise between nodes lo and hi that stand above the segment and let no beam
// through (V-B): the candidate face of a step.
struct Face {
    int count = 0;
    int below_top = 0;  // of which lie below the raised level (the face proper)
    bool tall = false;  // reaches more than max_step above lo
    float s_min = 1e30F, s_max = -1e30F, z_min = 1e30F, z_max = -1e30F;
};

Face FaceOf(const ColumnData& col, std::size_t i, PlanePoint lo, PlanePoint hi,
            const AnalysisParams& a) {
    Face f;
    const float slope = (hi.z - lo.z) / (hi.s - lo.s);
    for (std::size_t m = i; m < col.size() && col.p[m].s <= hi.s; ++m) {
        const PlanePoint q = col.p[m];
        const bool steep = q.z - lo.z > a.tan_climb * (q.s - lo.s);  // seen from the base
        const bool above = q.z - (lo.z + slope * (q.s - lo.s)) > a.bands.ground_band;
        if (!steep || !above || (col.flags[m] & kFlagFlexible) != 0 ||
            q.z >= hi.z + a.bands.ground_band) {
            continue;
        }
        ++f.count;
        f.tall |= q.z - lo.z > a.max_step && q.s < hi.s;
        if (q.z >= hi.z - a.bands.ground_band) continue;  // level with the top: not the face
        ++f.below_top;
        f.s_min = std::min(f.s_min, q.s);
        f.s_max = std::max(f.s_max, q.s);
        f.z_min = std::min(f.z_min, q.z);
        f.z_max = std::max(f.z_max, q.z);
    }
    return f;
}

// About as many returns as the beams put on a wall from lo up to hi at lo's distance (half of
// them, up to 3): a lone grass top before a surface riding on grass is no face.
int ReturnsNeeded(const ColumnData& col, PlanePoint lo, PlanePoint hi) {
    const float e_lo = std::atan2(lo.z - col.sensor_z, lo.s);
    const float e_hi = std::atan2(hi.z - col.sensor_z, lo.s);
    const float spacing = std::min(col.SpacingAt(e_lo), col.SpacingAt(e_hi));
    const float beams = (e_hi - e_lo) / std::max(1e-5F, spacing);
    return std::max(1, std::min(3, static_cast<int>(0.5F * beams)));
}

// The raised ground behind the face is bare ground: seen at the beams' own spacing (a quarter
// more) and staying up for half a vehicle length. Dense grass whose front stops the beams like
// a wall, or a lone grass top in the surface, fails this.
bool RaisedGroundPersists(const ColumnData& col, std::int32_t top, PlanePoint lo,
                          const AnalysisParams& a) {
    if (top < 0) return true;
    const auto t = static_cast<std::size_t>(top);
    const float half = 0.5F * a.window_length;
    for (std::size_t m = t + 1; m < col.size() && col.p[m].s <= col.p[t].s + half; ++m) {
        if (col.IsGroundLevel(m) && col.p[m].z < lo.z + a.max_step) return false;
    }
    return col.SurfaceSeen(t, 0.0F, half, 1.25F, 0.05F);
}

}  // namespace

void MarkSteps(ColumnData* col, const AnalysisParams& a) {
    const auto& nodes = col->profile.Nodes();
    // The first point at or past lo: found only for the (few) segments rising by more than a
    // step, by a sweep that resumes where the last one stopped, as the nodes ascend in s.
    std::size_t i = 0;
    for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
        const PlanePoint lo = nodes[k];
        const PlanePoint hi = nodes[k + 1];
        if (!(hi.z - lo.z > a.max_step)) continue;
        while (i < col->size() && col->p[i].s < lo.s) ++i;  // a vertical face shares lo's s
        const Face f = FaceOf(*col, i, lo, hi, a);
        // The face must rise steeply; only where the beams are too sparse to put two returns
        // on it (a VLP-16 at range) is a single return taken on trust.
        const int needed = ReturnsNeeded(*col, lo, hi);
        const bool vertical = f.below_top >= 2
                                  ? f.z_max - f.z_min >= a.tan_step_face * (f.s_max - f.s_min)
                                  : needed < 2;
        if (!f.tall || !vertical || f.count < needed ||
            !RaisedGroundPersists(*col, col->profile.NodePoints()[k + 1], lo, a)) {
            continue;
        }
        const float slope = (hi.z - lo.z) / (hi.s - lo.s);
        for (std::size_t m = i; m < col->size() && col->p[m].s <= hi.s; ++m) {
            const PlanePoint q = col->p[m];
            const bool steep = q.z - lo.z > a.tan_climb * (q.s - lo.s);
            const bool above = q.z - (lo.z + slope * (q.s - lo.s)) > a.bands.ground_band;
            if (steep && above && (col->flags[m] & kFlagFlexible) == 0 &&
                q.z < hi.z + a.bands.ground_band) {
                col->flags[m] |= kFlagStep;
            }
        }
    }
}

void RefineSurface(ColumnData* col, const AnalysisParams& a) {
    if (LowerRepair(col, a)) col->Classify(a.bands);
    if (RemoveObjects(col, a)) col->Classify(a.bands);
}

}  // namespace undergrowth::scan
