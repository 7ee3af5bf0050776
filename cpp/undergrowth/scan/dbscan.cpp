#include "undergrowth/scan/dbscan.hpp"

#include <algorithm>
#include <cmath>

namespace undergrowth::scan {
namespace {

// Members (above-ground points, by s) bucketed into strips of s, sorted by z inside each strip,
// so a query visits only the strips its ellipse spans and the z-range inside them: a wall,
// whose returns share one s, costs what its neighbourhood holds, not the whole wall.
class StripIndex {
public:
    void Build(const ColumnData& col, const std::vector<std::uint32_t>& members, float width) {
        width_ = width;
        by_z_.clear();
        z_.clear();
        start_.clear();
        if (members.empty()) return;
        s0_ = col.p[members.front()].s;
        const std::size_t strips = Strip(col.p[members.back()].s) + 1;
        start_.assign(strips + 1, 0);
        for (std::uint32_t m : members) ++start_[Strip(col.p[m].s) + 1];
        for (std::size_t k = 1; k <= strips; ++k) start_[k] += start_[k - 1];
        by_z_.resize(members.size());
        for (std::size_t k = 0; k < members.size(); ++k) by_z_[k] = static_cast<std::uint32_t>(k);
        // members are sorted by s, so each strip is a contiguous run already
        z_.resize(members.size());
        for (std::size_t c = 0; c < strips; ++c) {
            auto first = by_z_.begin() + static_cast<std::ptrdiff_t>(start_[c]);
            auto last = by_z_.begin() + static_cast<std::ptrdiff_t>(start_[c + 1]);
            std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) {
                return col.p[members[x]].z < col.p[members[y]].z;
            });
        }
        for (std::size_t k = 0; k < members.size(); ++k) z_[k] = col.p[members[by_z_[k]]].z;
    }

    // Calls visit(k) for every member k with s in [s_lo, s_hi] and z in [z_lo, z_hi].
    template <class Visit>
    void Query(float s_lo, float s_hi, float z_lo, float z_hi, Visit visit) const {
        if (start_.empty()) return;
        const std::size_t last = std::min(Strip(std::max(s_hi, s0_)), start_.size() - 2);
        for (std::size_t c = Strip(std::max(s_lo, s0_)); c <= last; ++c) {
            const auto b = z_.begin() + static_cast<std::ptrdiff_t>(start_[c]);
            const auto e = z_.begin() + static_cast<std::ptrdiff_t>(start_[c + 1]);
            for (auto it = std::lower_bound(b, e, z_lo); it != e && *it <= z_hi; ++it) {
                visit(by_z_[static_cast<std::size_t>(it - z_.begin())]);
            }
        }
    }

private:
    std::size_t Strip(float s) const { return static_cast<std::size_t>((s - s0_) / width_); }

    float s0_ = 0.0F;
    float width_ = 1.0F;
    std::vector<std::size_t> start_;
    std::vector<std::uint32_t> by_z_;
    std::vector<float> z_;
};

// Visits the members k != m inside member m's neighbourhood.
template <class Visit>
void ForNeighbours(const ColumnData& col, const std::vector<std::uint32_t>& members,
                   const StripIndex& index, std::size_t m, Visit visit) {
    const PlanePoint c = col.p[members[m]];
    const Radius e = col.radius[members[m]];
    index.Query(c.s - e.s, c.s + e.s, c.z - e.eps, c.z + e.eps, [&](std::uint32_t k) {
        if (k == m) return;
        const PlanePoint q = col.p[members[k]];
        const float ds = (q.s - c.s) / e.s;
        const float dz = (q.z - c.z) / e.eps;
        if (ds * ds + dz * dz <= 1.0F) visit(k);
    });
}

// Union-find over member positions, with path halving.
struct Forest {
    std::vector<std::uint32_t> parent;
    void Reset(std::size_t n) {
        parent.resize(n);
        for (std::size_t k = 0; k < n; ++k) parent[k] = static_cast<std::uint32_t>(k);
    }
    std::uint32_t Find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void Join(std::uint32_t x, std::uint32_t y) { parent[Find(x)] = Find(y); }
};

}  // namespace

Radius RadiusOf(const ColumnData& col, std::size_t i, const AnalysisParams& a) {
    const PlanePoint p = col.p[i];
    const float dz = p.z - col.sensor_z;
    const float r = std::sqrt(p.s * p.s + dz * dz);
    const float spacing = col.SpacingAt(col.elevation[i]);
    const float eps = std::max(a.eps_min + a.eps_per_metre * r, a.eps_beams * r * spacing);
    return {eps, eps};
}

namespace {

// Links members hit by neighbouring beams (consecutive in elevation) on a level surface: |dz|
// within eps and |ds| within 1.2 bare-ground gaps at their height (at most 3 eps). A rock's
// top or a branch seen at a grazing angle is sampled that sparsely along s.
void LinkGrazing(ColumnData* col, const std::vector<std::uint32_t>& members, Forest* forest,
                 std::vector<std::uint8_t>* linked) {
    std::vector<std::uint32_t>& order = col->queue_scratch;  // member positions by elevation
    order.resize(members.size());
    for (std::size_t k = 0; k < members.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
    std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
        return col->elevation[members[x]] < col->elevation[members[y]];
    });
    for (std::size_t k = 1; k < order.size(); ++k) {
        const std::uint32_t u = order[k - 1];
        const std::uint32_t v = order[k];
        const PlanePoint p = col->p[members[u]];
        const PlanePoint q = col->p[members[v]];
        const float eps = std::max(col->radius[members[u]].eps, col->radius[members[v]].eps);
        const float ds = std::abs(q.s - p.s);
        if (std::abs(q.z - p.z) > eps || ds <= eps) continue;  // DBSCAN has judged those
        const float gap = col->BareGap(std::min(p.s, q.s), col->sensor_z - std::max(p.z, q.z));
        if (ds > std::min(3.0F * eps, 1.2F * gap)) continue;
        forest->Join(u, v);
        (*linked)[u] = (*linked)[v] = 1;
    }
}

}  // namespace

int RangeDbscan(ColumnData* col, const AnalysisParams& a) {
    std::vector<std::int32_t>& id = col->cluster;
    std::fill(id.begin(), id.end(), -1);
    col->radius.resize(col->size());
    std::vector<std::uint32_t>& members = col->index_scratch;  // above-ground points, by s
    members.clear();
    for (std::size_t i = 0; i < col->size(); ++i) {
        if (!col->IsAbove(i)) continue;
        members.push_back(static_cast<std::uint32_t>(i));
        col->radius[i] = RadiusOf(*col, i, a);
    }
    StripIndex index;
    index.Build(*col, members, a.eps_min);
    const std::size_t n = members.size();
    // Core points have min_points - 1 neighbours; with min_points <= 2 every linked point is.
    std::vector<std::uint8_t> core(n, 1);
    if (a.min_points > 2) {
        for (std::size_t m = 0; m < n; ++m) {
            int count = 1;
            ForNeighbours(*col, members, index, m, [&count](std::uint32_t) { ++count; });
            core[m] = count >= a.min_points ? 1 : 0;
        }
    }
    Forest forest;
    forest.Reset(n);
    std::vector<std::uint8_t>& linked = col->byte_scratch;
    linked.assign(n, 0);
    for (std::size_t m = 0; m < n; ++m) {
        if (!core[m]) continue;
        ForNeighbours(*col, members, index, m, [&](std::uint32_t k) {
            if (!core[k] && linked[k]) return;  // a border point already claimed
            forest.Join(static_cast<std::uint32_t>(m), k);
            linked[m] = linked[k] = 1;
        });
    }
    LinkGrazing(col, members, &forest, &linked);
    // Cluster ids by first appearance along s; points never linked are noise.
    std::vector<std::int32_t> root_id(n, -1);
    int clusters = 0;
    for (std::size_t m = 0; m < n; ++m) {
        if (!linked[m]) continue;
        std::int32_t& r = root_id[forest.Find(static_cast<std::uint32_t>(m))];
        if (r < 0) r = clusters++;
        id[members[m]] = r;
    }
    return clusters;
}

}  // namespace undergrowth::scan
