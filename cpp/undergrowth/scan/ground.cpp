#include "undergrowth/scan/ground.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace undergrowth::scan {
namespace {

// Tracks the least-slope and the lowest candidate of C_i. Candidates arrive in ascending s, so
// `<=` keeps the farther of equal ones, which x_max of Eq. 2 would pick anyway.
struct CandidateTracker {
    double gs;
    double gz;
    std::int32_t least_slope = -1;
    std::int32_t lowest = -1;
    double best_slope = std::numeric_limits<double>::infinity();
    double best_z = std::numeric_limits<double>::infinity();

    void Offer(const PlanePoint& p, std::int32_t index) {
        const double slope = (p.z - gz) / (p.s - gs);
        if (slope <= best_slope) {
            best_slope = slope;
            least_slope = index;
        }
        if (p.z <= best_z) {
            best_z = p.z;
            lowest = index;
        }
    }
    bool Empty() const { return lowest < 0; }
};

// The nearest point q of M_i (in_cone) within lookahead ahead of candidate c that lies lower
// than c by more than the climb limit allows over their distance; -1 if there is none.
// "Lower by more than tan_climb * ds" is key[q] < key[c] with key = z + tan_climb * s, so the
// search follows the chain of next-lower keys: every index between q and lower[q] has a key
// at least key[q], and none of them can undercut c where q cannot. The exact test decides on
// the points the chain stops at; its threshold is key[c] plus a margin far above the rounding
// of either form, so the chain never skips a point the exact test would take.
template <class InCone>
std::int32_t Undercut(const PlanePoint* points, std::int32_t count, std::int32_t c,
                      const InCone& in_cone, const RepresentativeSearch& search, const double* key,
                      const std::int32_t* lower) {
    const PlanePoint& pc = points[c];
    const double end = pc.s + search.lookahead;
    const double threshold = key[c] + 1e-9;
    std::int32_t k = c + 1;
    while (k < count) {
        while (k < count && key[k] >= threshold) k = lower[k];
        if (k >= count || !(points[k].s <= end)) return -1;
        const double ds = points[k].s - pc.s;
        if (ds > 0.0 && pc.z - points[k].z > search.tan_climb * ds && in_cone(points[k])) {
            return k;
        }
        ++k;
    }
    return -1;
}

// key[k] = z + tan_climb * s and lower[k], the nearest index after k with a smaller key
// (count where there is none), by one sweep back. The stack of that sweep needs no array of its
// own: from k + 1 down it is the chain k + 1, lower[k + 1], lower[lower[k + 1]], ..., count,
// and popping is following lower.
void NextLower(const PlanePoint* points, std::int32_t count, double tan_climb,
               RepresentativeScratch* scratch) {
    const auto n = static_cast<std::size_t>(count);
    scratch->key.resize(n);
    scratch->lower.resize(n);
    double* key = scratch->key.data();
    std::int32_t* lower = scratch->lower.data();
    for (std::size_t k = 0; k < n; ++k) {
        key[k] = static_cast<double>(points[k].z) + tan_climb * static_cast<double>(points[k].s);
    }
    for (std::int32_t k = count; k-- > 0;) {
        std::int32_t j = k + 1;  // the stack's top
        while (j < count && key[j] >= key[k]) j = lower[j];
        lower[k] = j;
    }
}

}  // namespace

void ExtractRepresentatives(const PlanePoint* points, std::size_t n, PlanePoint gr0,
                            const RepresentativeSearch& search, std::vector<std::int32_t>* reps,
                            RepresentativeScratch* scratch) {
    const auto count = static_cast<std::int32_t>(n);
    RepresentativeScratch local;
    if (scratch == nullptr) scratch = &local;
    NextLower(points, count, search.tan_climb, scratch);
    const double* key = scratch->key.data();
    const std::int32_t* lower = scratch->lower.data();
    double gs = gr0.s;
    double gz = gr0.z;
    double last_slope = 0.0;  // of the last segment gr_{i-1} -> gr_i
    double tan_gap_of = std::numeric_limits<double>::quiet_NaN();  // tan_gap's rise
    double tan_gap = 0.0;
    const double climb_angle = std::atan(search.tan_climb);
    // First point strictly beyond gr_0.
    std::int32_t j = 0;
    while (j < count && !(points[j].s > gs)) ++j;
    while (j < count) {
        auto in_cone = [&](const PlanePoint& p) {
            const double ds = p.s - gs;
            return ds > 0.0 && std::abs(p.z - gz) < search.tan_climb * ds;
        };
        CandidateTracker c{gs, gz};
        std::int32_t k = j;
        const double limit = gs + search.d_min;
        for (; k < count && points[k].s <= limit; ++k) {
            if (in_cone(points[k])) c.Offer(points[k], k);
        }
        if (c.Empty()) {
            // No candidate within d_min: the search continues to the nearest point of M_i, and
            // the window slides there: C_i = {p in M_i : p.s <= s_min(M_i) + d_min}. Eq. 1
            // reads C_i = {s_min(M_i)} here; after a gap (a shadow, sparse beams) that nearest
            // point is often a grass top while a penetrating ground return lies a few cm
            // farther, so the sliding window lets the least-slope / lowest rule pick it.
            // Across the gap the surface rises no steeper than the last segment plus
            // gap_climb (beyond gap_rise): see the header.
            // (The limit is computed only for a point above gap_above, once per rise; every
            // falling or level last slope gives the same.)
            const double rise = std::max(0.0, last_slope);
            auto limit_tan = [&] {
                if (rise != tan_gap_of) {
                    tan_gap_of = rise;
                    tan_gap = std::tan(std::min(climb_angle, std::atan(rise) + search.gap_climb));
                }
                return tan_gap;
            };
            auto in_reach = [&](const PlanePoint& p) {
                return in_cone(p) && (p.z <= search.gap_above ||
                                      p.z - gz <= search.gap_rise + limit_tan() * (p.s - gs));
            };
            while (k < count && !in_reach(points[k])) ++k;
            if (k == count) break;  // M_i is empty: the surface ends here.
            const double slid_limit = points[k].s + search.d_min;
            for (; k < count && points[k].s <= slid_limit; ++k) {
                if (in_reach(points[k])) c.Offer(points[k], k);
            }
        }
        const std::int32_t a = c.least_slope;
        const std::int32_t b = c.lowest;
        std::int32_t next = points[a].s > points[b].s ? a : b;
        // Beyond the paper: a candidate that a return shortly ahead undercuts by more than the
        // descent limit cannot be load-bearing: the beam passed beneath or through it (a grass
        // top, a twig). The surface goes to that penetrating return instead, if it lies in M_i.
        for (std::int32_t q = Undercut(points, count, next, in_cone, search, key, lower); q >= 0;
             q = Undercut(points, count, next, in_cone, search, key, lower)) {
            next = q;
        }
        reps->push_back(next);
        if (points[next].s - gs > 1e-6) last_slope = (points[next].z - gz) / (points[next].s - gs);
        gs = points[next].s;
        gz = points[next].z;
        j = next + 1;
        while (j < count && !(points[j].s > gs)) ++j;
    }
}

void DropFloatingRepresentatives(const PlanePoint* points, std::size_t n, float sensor_z,
                                 float tolerance, std::vector<std::int32_t>* reps) {
    if (reps->empty() || n == 0) return;
    // One sweep back from the far end: before each representative is judged, the points beyond
    // it join `lowest`, the least slope (z - sensor_z) / s of the lines of sight to them (the
    // same minimum, taken in the same order, as a suffix-minimum table, without the table and
    // the second sweep to look it up). The kept representatives gather at the back, in order.
    constexpr float kBeyond = 0.05F;  // [m] a return this far past r along s, at least
    std::vector<std::int32_t>& r = *reps;
    float lowest = std::numeric_limits<float>::infinity();
    std::size_t j = n;  // first point beyond the current representative
    std::size_t kept = r.size();
    for (std::size_t k = r.size(); k-- > 0;) {
        const PlanePoint& p = points[static_cast<std::size_t>(r[k])];
        for (; j > 0 && points[j - 1].s > p.s + kBeyond; --j) {
            const PlanePoint& q = points[j - 1];
            const float m =
                q.s > 0.0F ? (q.z - sensor_z) / q.s : std::numeric_limits<float>::infinity();
            lowest = std::min(lowest, m);
        }
        const float beam = sensor_z + lowest * p.s;          // the lowest beam beyond, at p.s
        if (p.s > 0.0F && p.z - beam > tolerance) continue;  // a beam passed beneath it
        r[--kept] = r[k];                                    // kept > k: that slot was read already
    }
    r.erase(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(kept));
}

void GroundProfile::Reset(PlanePoint gr0) {
    nodes_.clear();
    points_.clear();
    nodes_.push_back(gr0);
    points_.push_back(-1);
}

void GroundProfile::Append(PlanePoint node, std::int32_t point) {
    nodes_.push_back(node);
    points_.push_back(point);
}

void GroundProfile::AppendAll(const PlanePoint* points, const std::vector<std::int32_t>& reps) {
    const std::size_t first = nodes_.size();
    nodes_.resize(first + reps.size());
    points_.resize(first + reps.size());
    for (std::size_t k = 0; k < reps.size(); ++k) {
        nodes_[first + k] = points[static_cast<std::size_t>(reps[k])];
        points_[first + k] = reps[k];
    }
}

bool GroundProfile::Insert(PlanePoint node, std::int32_t point) {
    auto it = std::lower_bound(nodes_.begin(), nodes_.end(), node.s,
                               [](const PlanePoint& p, float v) { return p.s < v; });
    if (it != nodes_.end() && it->s == node.s) return false;
    const auto k = it - nodes_.begin();
    nodes_.insert(it, node);
    points_.insert(points_.begin() + k, point);
    return true;
}

void GroundProfile::Erase(std::size_t first, std::size_t last) {
    nodes_.erase(nodes_.begin() + static_cast<std::ptrdiff_t>(first),
                 nodes_.begin() + static_cast<std::ptrdiff_t>(last));
    points_.erase(points_.begin() + static_cast<std::ptrdiff_t>(first),
                  points_.begin() + static_cast<std::ptrdiff_t>(last));
}

std::size_t GroundProfile::SegmentAt(float s) const {
    auto it = std::upper_bound(nodes_.begin(), nodes_.end(), s,
                               [](float v, const PlanePoint& p) { return v < p.s; });
    std::size_t k = it == nodes_.begin() ? 0 : static_cast<std::size_t>(it - nodes_.begin()) - 1;
    return std::min(k, nodes_.size() - 2);
}

float GroundProfile::SlopeAt(float s) const {
    if (nodes_.size() < 2) return 0.0F;
    const std::size_t k = SegmentAt(s);
    if (s < nodes_.front().s) return 0.0F;  // level with gr_0 behind it
    const PlanePoint& a = nodes_[k];
    const PlanePoint& b = nodes_[k + 1];
    return (b.z - a.z) / (b.s - a.s);
}

void GroundProfile::SlopesAlong(const PlanePoint* points, std::size_t n, float* slope,
                                const PointClass* only) const {
    // The nodes read through a pointer taken once: the stores below could alias them for the
    // compiler.
    const PlanePoint* const nodes = nodes_.data();
    const std::size_t m = nodes_.size();
    const float first = m > 0 ? nodes[0].s : 0.0F;
    std::size_t k = 0;  // SegmentAt's segment: nodes[k].s <= s < nodes[k + 1].s, clamped
    // The segment's slope, computed once per segment rather than once per point on it.
    std::size_t slope_of = m;  // the segment `rise` belongs to (m: none yet)
    float rise = 0.0F;
    for (std::size_t i = 0; i < n; ++i) {
        if (only != nullptr && only[i] != PointClass::kGround) continue;
        const float s = points[i].s;
        if (m < 2 || s < first) {
            slope[i] = 0.0F;
            continue;
        }
        while (k + 2 < m && !(s < nodes[k + 1].s)) ++k;
        if (k != slope_of) {
            const PlanePoint& a = nodes[k];
            const PlanePoint& b = nodes[k + 1];
            rise = (b.z - a.z) / (b.s - a.s);
            slope_of = k;
        }
        slope[i] = rise;
    }
}

float GroundProfile::HeightAt(float s, float extrapolation) const {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    if (nodes_.empty() || !std::isfinite(s)) return nan;
    const PlanePoint& first = nodes_.front();
    const PlanePoint& last = nodes_.back();
    if (s < first.s) return first.s - s <= extrapolation ? first.z : nan;
    if (s > last.s) {
        if (s - last.s > extrapolation) return nan;
        if (nodes_.size() < 2) return last.z;
        const PlanePoint& prev = nodes_[nodes_.size() - 2];
        return last.z + (last.z - prev.z) / (last.s - prev.s) * (s - last.s);
    }
    // First node with node.s >= s; the segment is [it - 1, it].
    auto it = std::lower_bound(nodes_.begin(), nodes_.end(), s,
                               [](const PlanePoint& p, float v) { return p.s < v; });
    if (it->s == s || it == nodes_.begin()) return it->z;
    const PlanePoint& b = *it;
    const PlanePoint& a = *(it - 1);
    return a.z + (b.z - a.z) * ((s - a.s) / (b.s - a.s));
}

void ClassifyColumn(const PlanePoint* points, std::size_t n, const GroundProfile& profile,
                    const ClassBands& bands, float* ground_distance, PointClass* label) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const auto& nodes = profile.Nodes();
    // The nodes' span, read once: the stores below could alias the nodes for the compiler.
    const std::size_t m = nodes.size();
    const bool inner = m >= 2;
    const float first = inner ? nodes.front().s : 0.0F;
    const float last = inner ? nodes.back().s : 0.0F;
    std::size_t k = 0;  // the segment [k, k + 1] of the sweep; points are sorted by s
    for (std::size_t i = 0; i < n; ++i) {
        const float s = points[i].s;
        float zg = nan;
        if (inner && s >= first && s <= last) {
            while (k + 2 < m && nodes[k + 1].s < s) ++k;
            const PlanePoint& a = nodes[k];
            const PlanePoint& b = nodes[k + 1];
            zg = s == b.s ? b.z : a.z + (b.z - a.z) * ((s - a.s) / (b.s - a.s));
        } else {
            zg = profile.HeightAt(s, bands.extrapolation);  // the extensions at either end
        }
        if (std::isnan(zg)) {
            ground_distance[i] = nan;
            label[i] = PointClass::kUnknown;
            continue;
        }
        const float d = points[i].z - zg;
        ground_distance[i] = d;
        label[i] = ClassOfHeight(d, bands);
    }
}

}  // namespace undergrowth::scan
