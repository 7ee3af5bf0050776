#include "undergrowth/scan/column_data.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "undergrowth/core/fast_math.hpp"
#include "undergrowth/core/radix_sort.hpp"

namespace undergrowth::scan {

AnalysisParams AnalysisParams::From(const Config& c) {
    AnalysisParams a;
    a.bands.ground_band = static_cast<float>(c.scan.ground_band);
    a.bands.near_max = static_cast<float>(c.NearGroundMax());
    a.bands.sky_min = static_cast<float>(c.SkyMin());
    a.bands.extrapolation = static_cast<float>(c.scan.extrapolation);
    a.search.d_min = c.scan.d_min;
    a.search.tan_climb = std::tan(c.vehicle.ClimbLimit());
    a.search.lookahead = c.scan.lookahead;
    a.search.gap_rise = c.vehicle.max_step;
    a.search.gap_climb = c.scan.gap_climb_deg * kDegToRad;
    a.tan_climb = static_cast<float>(a.search.tan_climb);
    a.tan_descent = static_cast<float>(std::tan(c.vehicle.DescentLimit()));
    a.max_step = static_cast<float>(c.vehicle.max_step);
    a.floating_margin = static_cast<float>(c.scan.floating_margin);
    a.negative_length = static_cast<float>(0.5 * c.vehicle.wheel_diameter);
    a.clearance = static_cast<float>(c.vehicle.ground_clearance);
    a.bumper_top = static_cast<float>(c.vehicle.bumper_top);
    a.vehicle_height = static_cast<float>(c.vehicle.height);
    a.max_range = static_cast<float>(c.scan.max_range);
    a.window_length = static_cast<float>(c.vehicle.length);
    a.window_stride = static_cast<float>(c.vehicle.length * (1.0 - c.terrain.roughness_overlap));
    a.ledge_length = static_cast<float>(c.terrain.ledge_length);
    a.tan_step_face = static_cast<float>(std::tan(c.terrain.step_face_deg * kDegToRad));
    a.tan_hole_depression = static_cast<float>(std::tan(c.terrain.hole_depression_deg * kDegToRad));
    a.beam_spacing = static_cast<float>(c.vegetation.BeamSpacing());
    a.shadow_tolerance = static_cast<float>(c.vegetation.shadow_tolerance);
    a.flexible_share = static_cast<float>(c.vegetation.flexible_share);
    a.permeability_min = static_cast<float>(c.vegetation.permeability_min);
    a.eps_min = static_cast<float>(c.cluster.eps_min);
    a.eps_per_metre = static_cast<float>(c.cluster.eps_per_metre);
    a.eps_beams = static_cast<float>(c.cluster.eps_beams);
    a.min_points = c.cluster.min_points;
    a.trunk_reach = static_cast<float>(c.cluster.trunk_reach);
    a.trunk_from = static_cast<float>(0.5 * c.vehicle.height);
    a.bush_top =
        c.cluster.bush_above > 0.0 ? static_cast<float>(c.SkyMin() + c.cluster.bush_above) : 0.0F;
    a.roughness_ref = static_cast<float>(c.rating.roughness_ref);
    return a;
}

void ColumnData::ResetPerPoint(const float* elevations) {
    ResetPerPoint(elevations, -std::numeric_limits<float>::infinity());
    for (std::size_t i = 0; i < p.size(); ++i) {
        top_elevation = std::max(top_elevation, elevation[i]);
    }
}

void ColumnData::ResetPerPoint(const float* elevations, float top) {
    const std::size_t n = p.size();
    height.assign(n, std::numeric_limits<float>::quiet_NaN());
    cls.assign(n, PointClass::kUnknown);
    flags.assign(n, 0);
    roughness.assign(n, 0.0F);
    cluster.assign(n, -1);
    obstacle.assign(n, Obstacle::kNone);
    rating.assign(n, 0.0F);
    windows.clear();
    arrival.clear();
    ground_listed = false;
    top_elevation = top;
    if (elevations == nullptr) {
        elevation.resize(n);
        for (std::size_t i = 0; i < n; ++i) elevation[i] = FastAtan2(p[i].z - sensor_z, p[i].s);
    } else if (elevations != elevation.data()) {  // else already in place
        elevation.assign(elevations, elevations + n);
    }
}

void ColumnData::Classify(const ClassBands& bands) {
    ClassifyColumn(p.data(), p.size(), profile, bands, height.data(), cls.data());
    ground_listed = false;
    const auto& nodes = profile.NodePoints();
    for (std::int32_t k : nodes) {
        if (k < 0) continue;
        height[static_cast<std::size_t>(k)] = 0.0F;
        cls[static_cast<std::size_t>(k)] = PointClass::kGround;
    }
}

const std::vector<std::uint32_t>& ColumnData::ListGround() {
    if (ground_listed) return ground_scratch;
    std::vector<std::uint32_t>& ground = ground_scratch;
    ground.resize(size());  // (written by index: push_back's growth check costs more)
    std::size_t grounds = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        if (cls[i] == PointClass::kGround) ground[grounds++] = static_cast<std::uint32_t>(i);
    }
    ground.resize(grounds);
    ground_listed = true;
    return ground;
}

float ColumnData::SensorHeightOver(float s, float extrapolation) const {
    return sensor_z - profile.HeightAt(s, extrapolation);
}

void ColumnData::IndexBeams() const {
    const std::size_t m = beam_elevation.size();
    beam_lut.clear();
    beam_lut_for = 0;
    if (m < 2) return;
    const float e0 = beam_elevation.front();
    const float range = beam_elevation.back() - e0;
    if (!(range > 0.0F)) return;
    const std::size_t bins = 2 * m;
    beam_lut_e0 = e0;
    beam_lut_scale = static_cast<float>(bins) / range;
    beam_lut.resize(bins);
    std::size_t k = 0;
    const float width = range / static_cast<float>(bins);
    for (std::size_t b = 0; b < bins; ++b) {
        const float start = e0 + static_cast<float>(b) * width;  // a guess; SpacingAt is exact
        while (k < m && beam_elevation[k] < start) ++k;
        beam_lut[b] = static_cast<std::uint32_t>(k);
    }
    beam_lut_for = m;
}

float ColumnData::SpacingAt(float elevation) const {
    if (beam_elevation.empty()) return beam_spacing;
    std::size_t k = 0;
    if (beam_lut_for == beam_elevation.size() && !beam_lut.empty()) {
        // The bin's guess, then exactly std::lower_bound's index whatever the rounding.
        const float x = (elevation - beam_lut_e0) * beam_lut_scale;
        const auto last = static_cast<float>(beam_lut.size() - 1);
        const auto bin = static_cast<std::size_t>(x > 0.0F ? (x < last ? x : last) : 0.0F);
        k = beam_lut[bin];
        while (k > 0 && beam_elevation[k - 1] >= elevation) --k;
        while (k < beam_elevation.size() && beam_elevation[k] < elevation) ++k;
    } else {
        if (++spacing_queries == kIndexAfter) IndexBeams();  // for the next queries
        auto it = std::lower_bound(beam_elevation.begin(), beam_elevation.end(), elevation);
        k = static_cast<std::size_t>(it - beam_elevation.begin());
    }
    if (k == beam_elevation.size() ||
        (k > 0 && elevation - beam_elevation[k - 1] < beam_elevation[k] - elevation)) {
        --k;
    }
    return beam_gap[k];
}

namespace {
// tan of a small angle [rad] (a beam spacing, at most a few degrees), to 0.01 %.
float TanSmall(float a) { return a * (1.0F + a * a * (1.0F / 3.0F)); }
}  // namespace

// With tan(depression) = h / s and t = tan(spacing), the next beam's depression has
// tan = (h / s - t) / (1 + t h / s): it lands at h (s + h t) / (h - s t).
float ColumnData::BareGap(float s, float h) const {
    const float inf = std::numeric_limits<float>::infinity();
    if (!(h > 0.05F)) return inf;
    s = std::max(s, 0.0F);
    const float t = TanSmall(SpacingAt(-FastAtan2(h, s)));
    const float den = h - s * t;
    if (!(den > 1e-6F)) return inf;
    return std::max(0.0F, h * (s + h * t) / den - s);
}

// The previous beam lands at h (s - h t) / (h + s t).
float ColumnData::BareGapBefore(float s, float h) const {
    if (!(h > 0.05F) || !(s > 0.0F)) return 0.0F;
    const float t = TanSmall(SpacingAt(-FastAtan2(h, s)));
    const float prev = h * (s - h * t) / (h + s * t);
    return prev > 0.0F ? s - prev : s;
}

bool ColumnData::SurfaceSeen(std::size_t i, float before, float after, float beams,
                             float slack) const {
    auto allowed = [&](const PlanePoint& q) {
        return beams * BareGap(q.s, sensor_z - q.z) + slack;
    };
    const float s0 = p[i].s - before;
    std::size_t next = i;
    for (std::size_t k = i; before > 0.0F && k-- > 0;) {  // behind
        if (!IsGroundLevel(k)) continue;
        if (p[next].s - p[k].s > allowed(p[k])) return false;
        if (p[k].s < s0) break;
        next = k;
    }
    const float s1 = p[i].s + after;
    std::size_t prev = i;
    for (std::size_t k = i + 1; k < p.size() && p[prev].s < s1; ++k) {  // ahead
        if (!IsGroundLevel(k)) continue;
        if (p[k].s - p[prev].s > allowed(p[prev])) return false;
        prev = k;
    }
    return true;
}

float EstimateBeamSpacing(ColumnData* col, float fallback, const float* arrival) {
    constexpr float kSameBeam = 0.02F * 3.14159265F / 180.0F;  // firings of one beam
    constexpr float kMaxGap = 5.0F * 3.14159265F / 180.0F;
    std::vector<float>& e = col->scratch;
    const auto less = [](float a, float b) { return a < b; };
    bool sorted = false;
    if (arrival != nullptr) {
        // Beam by beam, top down or bottom up: turned ascending, then a budgeted insertion
        // sort orders the few firings out of place; past the budget the general sort ends it.
        const std::size_t n = col->elevation.size();
        e.assign(arrival, arrival + n);
        if (n > 1 && e.front() > e.back()) std::reverse(e.begin(), e.end());
        sorted = InsertionSort(e.data(), n, less, 2 * n + 16);
    } else {
        e.assign(col->elevation.begin(), col->elevation.end());
    }
    if (!sorted) QuantisedSortBy(&e, &col->sort_scratch, [](float v) { return v; }, less);
    // Distinct elevations (one per beam).
    std::vector<float>& beams = col->beam_elevation;
    beams.resize(e.size());  // (written by index: push_back's growth check costs more)
    std::size_t m = 0;
    for (float v : e) {
        if (m == 0 || v - beams[m - 1] > kSameBeam) beams[m++] = v;
    }
    beams.resize(m);
    if (m < 4) {
        beams.clear();
        col->beam_gap.clear();
        return fallback;
    }
    std::vector<float>& steps = col->scratch;  // e is no longer needed
    steps.resize(m - 1);
    for (std::size_t k = 1; k < m; ++k) steps[k - 1] = beams[k] - beams[k - 1];
    std::vector<float>& gap = col->beam_gap;
    gap.resize(m);
    for (std::size_t k = 0; k < m; ++k) {
        const float below = k > 0 ? steps[k - 1] : kMaxGap;
        const float above = k + 1 < m ? steps[k] : kMaxGap;
        gap[k] = std::min(below, above);  // a missing neighbour return widens only one side
    }
    auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
    std::nth_element(steps.begin(), mid, steps.end());
    const float median = *mid;
    for (float& g : gap) {
        if (g > 3.0F * median) g = median;  // an isolated return: fall back to the median
    }
    // The table of SpacingAt waits until the column asks often enough to need it.
    col->beam_lut.clear();
    col->beam_lut_for = 0;
    col->spacing_queries = 0;
    return median;
}

}  // namespace undergrowth::scan
