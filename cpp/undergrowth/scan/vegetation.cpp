#include "undergrowth/scan/vegetation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace undergrowth::scan {
namespace {

struct Run {
    std::size_t begin;     // first point of the run
    std::size_t end;       // one past the last
    std::ptrdiff_t after;  // next ground-level point, -1 if none
};

// Where the beam through the occluder (s_o, z_o), over the surface at zg_o, would meet the
// surface behind it: the end of the shadow a solid occluder casts. Infinite if never.
float Landing(const ColumnData& col, PlanePoint o, float zg_o) {
    const float inf = std::numeric_limits<float>::infinity();
    if (!(o.s > 0.0F)) return inf;
    const float m = (o.z - col.sensor_z) / o.s;  // the ray: z = sensor_z + m s
    auto ray = [&](float s) { return col.sensor_z + m * s; };
    const auto& nodes = col.profile.Nodes();
    PlanePoint a{o.s, zg_o};
    auto first = std::upper_bound(nodes.begin(), nodes.end(), o.s,
                                  [](float v, const PlanePoint& p) { return v < p.s; });
    for (auto it = first; it != nodes.end(); ++it) {
        const PlanePoint b = *it;
        const float fa = ray(a.s) - a.z;
        const float fb = ray(b.s) - b.z;
        if (fb <= 0.0F) return a.s + (b.s - a.s) * fa / (fa - fb);
        a = b;
    }
    // Past the last node the surface continues its last segment.
    float slope = 0.0F;
    if (nodes.size() >= 2) {
        const PlanePoint& p = nodes[nodes.size() - 2];
        const PlanePoint& q = nodes.back();
        if (q.s > o.s) slope = (q.z - p.z) / (q.s - p.s);
    }
    const float fa = ray(a.s) - a.z;
    return m < slope ? a.s + fa / (slope - m) : inf;
}

void JudgeRun(ColumnData* col, const Run& run, const AnalysisParams& a) {
    // The occluder: the run's above-ground (not sky) point of greatest elevation.
    std::ptrdiff_t occ = -1;
    float best = -std::numeric_limits<float>::infinity();
    float s_far = -std::numeric_limits<float>::infinity();
    for (std::size_t i = run.begin; i < run.end; ++i) {
        if (col->cls[i] == PointClass::kSky) continue;
        const float e = col->Elevation(i);
        if (e > best) {
            best = e;
            occ = static_cast<std::ptrdiff_t>(i);
        }
        s_far = std::max(s_far, col->p[i].s);
    }
    if (occ < 0) return;  // only sky: nothing the robot could meet
    const auto o = static_cast<std::size_t>(occ);
    const PlanePoint po = col->p[o];
    const float d = col->height[o];
    const float h_occ = col->sensor_z - (po.z - d);  // sensor height over the surface there
    const float s_land = Landing(*col, po, po.z - d);

    const bool seen_behind = run.after >= 0;
    const float s_b = seen_behind ? col->p[static_cast<std::size_t>(run.after)].s : a.max_range;
    float h_b = col->SensorHeightOver(s_b, a.bands.extrapolation);
    if (!std::isfinite(h_b)) h_b = h_occ;
    const float end = s_b - col->BareGapBefore(s_b, h_b);  // where the previous beam would land
    const float h_shadow = end > s_far && end > 0.0F ? h_occ * (end - s_far) / end : 0.0F;

    std::uint8_t verdict = kFlagCompact;
    if (h_shadow > a.clearance) {
        verdict = kFlagSolid;
    } else if (seen_behind) {
        const float slack =
            std::isfinite(s_land) ? a.shadow_tolerance * col->BareGapBefore(s_land, h_occ) : 0.0F;
        // The return behind came through the structure only if its beam ran below the
        // occluder's: one from a higher beam passed over it (the roof of a car).
        const bool below = col->Elevation(static_cast<std::size_t>(run.after)) < col->Elevation(o);
        if (below && s_b < s_land - slack) verdict = kFlagFlexible;
    }
    const PointClass* const cls = col->cls.data();  // (a byte store could change the vectors)
    std::uint8_t* const flags = col->flags.data();
    for (std::size_t i = run.begin; i < run.end; ++i) {
        if (cls[i] != PointClass::kSky) flags[i] |= verdict;
    }
}

}  // namespace

void AnalyzeShadows(ColumnData* col, const AnalysisParams& a) {
    const std::size_t n = col->size();
    std::size_t i = 0;
    while (i < n) {
        if (!col->IsAbove(i)) {
            ++i;
            continue;
        }
        Run run{i, i, -1};
        while (run.end < n && col->IsAbove(run.end)) ++run.end;
        if (run.end < n && col->IsGroundLevel(run.end)) {
            run.after = static_cast<std::ptrdiff_t>(run.end);
        }
        JudgeRun(col, run, a);
        i = run.end;
    }
}

}  // namespace undergrowth::scan
