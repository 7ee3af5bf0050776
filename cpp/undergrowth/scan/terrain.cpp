#include "undergrowth/scan/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "undergrowth/core/fast_math.hpp"

namespace undergrowth::scan {
namespace {

struct Line {
    float a = 0.0F;  // z at s = 0
    float b = 0.0F;  // rise over run
};

// Least-squares line through nodes [first, last); requires last - first >= 2.
Line Fit(const std::vector<PlanePoint>& nodes, std::size_t first, std::size_t last) {
    double ms = 0.0;
    double mz = 0.0;
    const double n = static_cast<double>(last - first);
    for (std::size_t k = first; k < last; ++k) {
        ms += nodes[k].s;
        mz += nodes[k].z;
    }
    ms /= n;
    mz /= n;
    double sss = 0.0;
    double ssz = 0.0;
    for (std::size_t k = first; k < last; ++k) {
        sss += (nodes[k].s - ms) * (nodes[k].s - ms);
        ssz += (nodes[k].s - ms) * (nodes[k].z - mz);
    }
    const double b = sss > 0.0 ? ssz / sss : 0.0;
    return {static_cast<float>(mz - b * ms), static_cast<float>(b)};
}

void FlagBeneathRegions(ColumnData* col, const AnalysisParams& a) {
    const std::size_t n = col->size();
    if (n == 0) return;  // (memchr wants a valid pointer even for no bytes)
    // The next BENEATH_GROUND point at or after `from` (n if none), by memchr over the class
    // bytes: it scans many at a time, and most of a column is not beneath the ground.
    static_assert(sizeof(PointClass) == 1);
    const PointClass* const cls = col->cls.data();
    auto next_beneath = [cls, n](std::size_t from) {
        const void* hit =
            std::memchr(cls + from, static_cast<int>(PointClass::kBeneathGround), n - from);
        return hit == nullptr ? n
                              : static_cast<std::size_t>(static_cast<const PointClass*>(hit) - cls);
    };
    for (std::size_t i = next_beneath(0); i < n;) {
        std::size_t last = i;  // last beneath point of the region
        std::size_t j = i + 1;
        for (; j < n && col->cls[j] != PointClass::kGround; ++j) {
            if (col->cls[j] == PointClass::kBeneathGround) last = j;
        }
        if (col->p[last].s - col->p[i].s > a.negative_length) {
            for (std::size_t m = i; m <= last; ++m) {
                if (col->cls[m] == PointClass::kBeneathGround) col->flags[m] |= kFlagNegative;
            }
        }
        i = j < n ? next_beneath(j) : n;
    }
}

void FlagSteepDescents(ColumnData* col, const AnalysisParams& a) {
    const auto& nodes = col->profile.Nodes();
    // The first point at or past nodes[k]: found only for the (few) steep segments, by a sweep
    // that resumes where the last one stopped, as the nodes ascend in s.
    std::size_t i = 0;
    for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
        const float run = nodes[k + 1].s - nodes[k].s;
        if (!(nodes[k].z - nodes[k + 1].z > a.tan_descent * run)) continue;
        while (i < col->size() && col->p[i].s < nodes[k].s) ++i;
        for (std::size_t m = i; m < col->size() && col->p[m].s <= nodes[k + 1].s; ++m) {
            if (col->IsGroundLevel(m)) col->flags[m] |= kFlagNegative;
        }
    }
}

// The surface just before s_edge: a regression line over the nodes within one vehicle length,
// and the spread [m] of the ground returns about it.
struct Approach {
    Line line;
    float spread = 0.0F;
};

Approach ApproachTo(const ColumnData& col, std::size_t edge, const AnalysisParams& a) {
    const auto& nodes = col.profile.Nodes();
    const float s1 = col.p[edge].s;
    const float s0 = s1 - a.window_length;
    std::size_t first = 0;
    while (first < nodes.size() && nodes[first].s < s0) ++first;
    std::size_t last = first;
    while (last < nodes.size() && nodes[last].s <= s1) ++last;
    Approach out;
    out.line = last - first >= 2 ? Fit(nodes, first, last) : Line{col.p[edge].z, 0.0F};
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = edge + 1; i-- > 0 && col.p[i].s >= s0;) {
        if (col.cls[i] != PointClass::kGround) continue;
        const double r = col.p[i].z - (out.line.a + out.line.b * col.p[i].s);
        sum += r * r;
        ++count;
    }
    out.spread = count > 1 ? static_cast<float>(std::sqrt(sum / count)) : 0.0F;
    return out;
}

// An edge needs ground seen before it: another ground-level return within a vehicle length,
// or, for the column's first return, a height level with the wheels (gr_0). The first return
// of a multi-beam column often lies on grass tops half a metre up.
bool HasApproach(const ColumnData& col, std::size_t edge, const AnalysisParams& a) {
    for (std::size_t i = edge; i-- > 0 && col.p[i].s >= col.p[edge].s - a.window_length;) {
        if (col.IsGroundLevel(i)) return true;
    }
    const PlanePoint gr0 = col.profile.Nodes().front();
    return std::abs(col.p[edge].z - gr0.z) <= a.bands.ground_band;
}

// True when the returns behind the gap lie on a floor: level within the ground band over at
// least half of d_neg, and no deeper below the approach than the wheels step down. Then the
// gap hid only the flank of a shallow dip the robot drives through, not a hole's floor.
template <class Level>
bool ShallowFloor(const ColumnData& col, std::size_t b, Level level, const AnalysisParams& a) {
    const PlanePoint far = col.p[b];
    float z_lo = far.z;
    float z_hi = far.z;
    float s_end = far.s;
    for (std::size_t m = b + 1; m < col.size() && col.p[m].s <= far.s + a.negative_length; ++m) {
        if (!col.IsGroundLevel(m)) continue;
        z_lo = std::min(z_lo, col.p[m].z);
        z_hi = std::max(z_hi, col.p[m].z);
        s_end = col.p[m].s;
    }
    return s_end - far.s >= 0.5F * a.negative_length && z_hi - z_lo <= a.bands.ground_band &&
           level(far.s) - z_lo <= a.max_step;
}

// [m] the lowest return at or under the surface over `length` [m] before the edge (the edge
// itself included). In grass the surface rides on grass tops while beams between them reach
// down to the ground; a road or mown meadow before a ditch shows nothing lower than its edge.
float LowestBefore(const ColumnData& col, std::size_t edge, float length) {
    const float s0 = col.p[edge].s - length;
    float lowest = col.p[edge].z;
    for (std::size_t i = edge + 1; i-- > 0 && col.p[i].s >= s0;) {
        if (col.cls[i] == PointClass::kSky || col.cls[i] == PointClass::kFarGround) continue;
        lowest = std::min(lowest, col.p[i].z);
    }
    return lowest;
}

void FlagHoles(ColumnData* col, const AnalysisParams& a) {
    const std::size_t n = col->size();
    std::ptrdiff_t prev = -1;  // previous ground-level point
    bool above_between = false;
    // The sweep reads through pointers and a length taken once: to the compiler, the calls and
    // flag stores below could change the vectors and `a`, to be reloaded at every point.
    const PointClass* const cls = col->cls.data();
    const PlanePoint* const pts = col->p.data();
    const float d_neg = a.negative_length;
    for (std::size_t b = 0; b < n; ++b) {
        const PointClass c = cls[b];
        if (IsAboveClass(c)) above_between = true;
        if (!IsGroundLevelClass(c)) continue;
        // The bare-ground gap is never negative, so a gap within d_neg needs no more thought.
        // Returns above the ground between (grass, a rock) may cast the gap, a shadow; see
        // below for the one such gap that is a hole.
        if (prev >= 0 && pts[b].s - pts[static_cast<std::size_t>(prev)].s > d_neg) {
            const auto e = static_cast<std::size_t>(prev);
            const PlanePoint edge = col->p[e];
            const PlanePoint far = col->p[b];
            // The lowest returns the beams reached before the edge, over two vehicle lengths
            // (see below). Behind returns above the ground the gap is a shadow, unless its far
            // return lies deeper than the wheels step down under both these returns and the
            // approach (below): no shadow reaches below the ground (a ditch in grass, its floor
            // seen through the grass at the rim). Under the approach alone is no proof in tall
            // grass, whose surface rides on its tops; under the returns alone none on a slope
            // down.
            const float reach_back = 2.0F * a.window_length;
            const bool shadow =
                above_between && !(far.z < LowestBefore(*col, e, reach_back) - a.max_step);
            // (Each test below looks up the beam spacing or walks the column: it runs only when
            // the ones before it pass.)
            auto wider_than_bare = [&] {
                const float expected = col->BareGap(edge.s, col->sensor_z - edge.z);
                return far.s - edge.s - expected > a.negative_length;
            };
            // The return behind the gap must come from a higher beam than the edge's: that beam
            // passed over the edge and went down. A lower beam went through the edge instead
            // (grass tops seen as surface, penetrated by the beams beneath).
            auto over_edge = [&] {
                const float e_edge = col->Elevation(e);
                return col->Elevation(b) > e_edge + 0.5F * col->SpacingAt(e_edge);
            };
            if (!shadow && wider_than_bare() && over_edge() && HasApproach(*col, e, a) &&
                col->SurfaceSeen(e, 0.5F * a.window_length, 0.0F, 1.0F + a.shadow_tolerance,
                                 static_cast<float>(a.search.d_min))) {
                const Approach ap = ApproachTo(*col, e, a);
                // Deeper than the roughness of the approach (one vehicle length): a surface
                // riding on grass tops is rough, a road to a ditch is smooth.
                const float margin = a.bands.ground_band + 2.0F * ap.spread;
                // Never above the edge: a surface riding on grass tops extrapolates badly.
                auto level = [&ap, &edge](float s) {
                    return std::min(edge.z, ap.line.a + ap.line.b * s);
                };
                // And deeper than the beams already reached before the edge: behind grass tops
                // the far return lies on or in the grass, no lower than the ground seen through
                // it. (On a slope up to a ditch this asks a far wall seen from afar to lie lower
                // than the approach two lengths back; close by, where the beams reach deep into
                // the ditch, it still does.)
                const float seen = LowestBefore(*col, e, reach_back);
                const float below = level(far.s) - margin;
                // Seen at a grazing angle, a drop alone proves no hole: the beams do not get
                // through grass there, the surface rides on its tops, and the bare ground
                // beyond a meadow lies as far below them as a ditch's floor below its rim.
                // (On three of the simulator's random courses, 90 % of the NEGATIVE returns
                // seen under 12 degrees lay on no hole.) There the far side must be seen as
                // well: a return within a vehicle length beyond the far one, back up at the
                // approach's level (a ditch's far wall or rim). Close by, where the beams look
                // into the hole steeply, the drop is enough (a drop-off has no far side).
                auto far_side = [&] {
                    for (std::size_t m = b + 1; m < n && pts[m].s <= far.s + a.window_length; ++m) {
                        if (cls[m] != PointClass::kSky && pts[m].z >= level(pts[m].s) - margin) {
                            return true;
                        }
                    }
                    return false;
                };
                // The angle is the beam's to the approach where that falls away: on a slope
                // down, the beam meets the ground at its depression less the slope, as grazing
                // as on the flat much farther off (a 9 degree slope down, 12 m ahead, puts the
                // edge 1.9 m below the ground under the wheels: 15 degrees below the sensor,
                // 6 to the ground). On a slope up, the horizon stays the reference.
                // With h the sensor's height over the edge, g the fall of the approach and t
                // the tangent of the limit: atan(h / s) - atan(g) >= limit, without the atans.
                const float h = col->sensor_z - edge.z;
                const float g = std::max(0.0F, -ap.line.b);
                const float t = a.tan_hole_depression;
                const bool steep = h >= t * edge.s + g * (edge.s + t * h);
                if ((!above_between || far.z < below - a.max_step) && far.z < below &&
                    far.z < seen - a.bands.ground_band && !ShallowFloor(*col, b, level, a) &&
                    (steep || far_side())) {
                    col->flags[e] |= kFlagNegative;
                    // The floor, where seen: returns deeper under the approach level than the
                    // wheels step down, up to a vehicle length on (a ditch in grass, whose
                    // grass and floor the beams reach behind the rim). Then the far wall and
                    // rim: everything below the approach level just behind.
                    float floor_end = far.s;
                    for (std::size_t m = b; m < n && col->p[m].s <= floor_end + a.negative_length;
                         ++m) {
                        if (col->cls[m] == PointClass::kSky) continue;
                        const float lv = level(col->p[m].s);
                        if (col->p[m].z < lv - a.max_step &&
                            col->p[m].s <= far.s + a.window_length) {
                            floor_end = col->p[m].s;
                        }
                        if (col->p[m].z < lv + a.bands.ground_band) col->flags[m] |= kFlagNegative;
                    }
                }
            }
        }
        prev = static_cast<std::ptrdiff_t>(b);
        above_between = false;
    }
}

}  // namespace

void ComputeRoughness(ColumnData* col, const AnalysisParams& a, std::int32_t column) {
    const auto& nodes = col->profile.Nodes();
    if (nodes.size() < 2) return;
    // The windows look at GROUND points only: their indices, gathered once, let the sweeps
    // below step over them alone (about half a column) instead of testing every point's class
    // in every window it lies in. (Same points in the same order: the same sums.)
    const std::vector<std::uint32_t>& ground = col->ListGround();
    const std::size_t grounds = ground.size();
    const PlanePoint* const p = col->p.data();
    const std::uint32_t* const g = ground.data();
    float* const roughness = col->roughness.data();
    const float start = nodes.front().s;
    const float stop = nodes.back().s;
    std::size_t first_node = 0;
    std::size_t first_ground = 0;  // into g
    for (float w0 = start;; w0 += a.window_stride) {
        const float w1 = w0 + a.window_length;
        while (first_node < nodes.size() && nodes[first_node].s < w0) ++first_node;
        std::size_t last_node = first_node;
        while (last_node < nodes.size() && nodes[last_node].s <= w1) ++last_node;
        while (first_ground < grounds && p[g[first_ground]].s < w0) ++first_ground;
        if (last_node - first_node >= 2) {
            const Line line = Fit(nodes, first_node, last_node);
            double sum = 0.0;
            std::size_t end = first_ground;  // one past the window's last GROUND point
            for (; end < grounds && p[g[end]].s <= w1; ++end) {
                const PlanePoint q = p[g[end]];
                const double r = q.z - (line.a + line.b * q.s);
                sum += r * r;
            }
            const std::size_t count = end - first_ground;
            const float variance = count > 0 ? static_cast<float>(sum / count) : 0.0F;
            for (std::size_t k = first_ground; k < end; ++k) {
                roughness[g[k]] = std::max(roughness[g[k]], variance);
            }
            RoughnessWindow w;
            w.column = column;
            w.s_begin = w0;
            w.s_end = std::min(w1, stop);
            w.slope = FastAtan2(line.b, 1.0F);
            w.variance = variance;
            col->windows.push_back(w);
        }
        if (w1 >= stop || !(a.window_stride > 0.0F)) break;
    }
}

void FindNegativeObstacles(ColumnData* col, const AnalysisParams& a) {
    FlagBeneathRegions(col, a);
    FlagSteepDescents(col, a);
    FlagHoles(col, a);
}

}  // namespace undergrowth::scan
