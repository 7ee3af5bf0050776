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

// Positions (into `members`) of the neighbours of member m.
void Neighbours(const ColumnData& col, const std::vector<std::uint32_t>& members,
                const StripIndex& index, std::size_t m, std::vector<std::uint32_t>* out) {
    out->clear();
    const PlanePoint c = col.p[members[m]];
    const Radius e = col.radius[members[m]];
    index.Query(c.s - e.s, c.s + e.s, c.z - e.eps, c.z + e.eps, [&](std::uint32_t k) {
        if (k == m) return;
        const PlanePoint q = col.p[members[k]];
        const float ds = (q.s - c.s) / e.s;
        const float dz = (q.z - c.z) / e.eps;
        if (ds * ds + dz * dz <= 1.0F) out->push_back(k);
    });
}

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

// Cluster ids joined by the grazing links, with path halving.
std::int32_t Find(std::vector<std::int32_t>* parent, std::int32_t c) {
    while ((*parent)[static_cast<std::size_t>(c)] != c) {
        (*parent)[static_cast<std::size_t>(c)] =
            (*parent)[static_cast<std::size_t>((*parent)[static_cast<std::size_t>(c)])];
        c = (*parent)[static_cast<std::size_t>(c)];
    }
    return c;
}

// Links members hit by neighbouring beams (consecutive in elevation) on a level surface: |dz|
// within eps and |ds| within 1.2 bare-ground gaps at their height (at most 3 eps). A rock's
// top or a branch seen at a grazing angle is sampled that sparsely along s. Returns the new
// number of clusters, ids compacted.
int LinkGrazing(ColumnData* col, const std::vector<std::uint32_t>& members, int clusters,
                const AnalysisParams& a) {
    std::vector<std::uint32_t>& order = col->queue_scratch;
    order.assign(members.begin(), members.end());
    std::sort(order.begin(), order.end(), [col](std::uint32_t x, std::uint32_t y) {
        return col->elevation[x] < col->elevation[y];
    });
    std::vector<std::int32_t>& id = col->cluster;
    std::vector<std::int32_t> parent(static_cast<std::size_t>(clusters));
    for (std::int32_t c = 0; c < clusters; ++c) parent[static_cast<std::size_t>(c)] = c;
    for (std::size_t k = 1; k < order.size(); ++k) {
        const std::uint32_t u = order[k - 1];
        const std::uint32_t v = order[k];
        const PlanePoint p = col->p[u];
        const PlanePoint q = col->p[v];
        const float eps = std::max(col->radius[u].eps, col->radius[v].eps);
        if (std::abs(q.z - p.z) > eps || std::abs(q.s - p.s) <= eps) continue;  // DBSCAN's
        const float gap = col->BareGap(std::min(p.s, q.s), col->sensor_z - std::max(p.z, q.z));
        if (std::abs(q.s - p.s) > std::min(3.0F * eps, 1.2F * gap)) continue;
        if (id[u] < 0 && id[v] < 0) {
            if (a.min_points > 2) continue;
            id[u] = id[v] = static_cast<std::int32_t>(parent.size());
            parent.push_back(id[u]);
        } else if (id[u] < 0 || id[v] < 0) {
            id[u] = id[v] = std::max(id[u], id[v]);
        } else {
            parent[static_cast<std::size_t>(Find(&parent, id[u]))] = Find(&parent, id[v]);
        }
    }
    // Compact ids in order of first appearance along s.
    std::vector<std::int32_t> compact(parent.size(), -1);
    int next = 0;
    for (std::int32_t& c : id) {
        if (c < 0) continue;
        std::int32_t& r = compact[static_cast<std::size_t>(Find(&parent, c))];
        if (r < 0) r = next++;
        c = r;
    }
    return next;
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
    std::vector<std::uint8_t>& visited = col->byte_scratch;
    visited.assign(members.size(), 0);
    std::vector<std::uint32_t>& queue = col->queue_scratch;
    std::vector<std::uint32_t>& nb = col->neighbour_scratch;
    int clusters = 0;
    for (std::size_t m = 0; m < members.size(); ++m) {
        if (visited[m]) continue;
        visited[m] = 1;
        Neighbours(*col, members, index, m, &nb);
        if (static_cast<int>(nb.size()) + 1 < a.min_points) continue;  // noise, for now
        const std::int32_t c = clusters++;
        id[members[m]] = c;
        queue.assign(nb.begin(), nb.end());  // expansion: only points still to reach
        for (std::size_t q = 0; q < queue.size(); ++q) {
            const std::uint32_t k = queue[q];
            if (id[members[k]] < 0) id[members[k]] = c;  // border or core
            if (visited[k]) continue;
            visited[k] = 1;
            Neighbours(*col, members, index, k, &nb);
            if (static_cast<int>(nb.size()) + 1 < a.min_points) continue;  // a border point
            for (std::uint32_t q2 : nb) {
                if (!visited[q2] || id[members[q2]] < 0) queue.push_back(q2);
            }
        }
    }
    return LinkGrazing(col, members, clusters, a);
}

}  // namespace undergrowth::scan
