#include "undergrowth/scan/dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "undergrowth/core/radix_sort.hpp"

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
        if (k != m && InNeighbourhood(c, e, col.p[members[k]])) visit(k);
    });
}

// Union-find over member positions, with path halving.
struct Forest {
    std::vector<std::uint32_t> parent;
    void Reset(std::size_t n) {
        parent.resize(n);
        for (std::size_t k = 0; k < n; ++k) parent[k] = static_cast<std::uint32_t>(k);
    }
    // Path halving, stopping one step early: most lookups start at a root or a root's child,
    // and those return after two loads and no store (halving a root's child rewrites its
    // parent with the same root). The trees, and so every later lookup, are as before.
    std::uint32_t Find(std::uint32_t x) {
        std::uint32_t* const up = parent.data();
        for (;;) {
            const std::uint32_t p = up[x];
            if (p == x) return x;
            const std::uint32_t g = up[p];
            if (g == p) return p;
            up[x] = g;
            x = g;
        }
    }
    void Join(std::uint32_t x, std::uint32_t y) { parent[Find(x)] = Find(y); }
};

// RadiusOf with the beam spacing at the point's elevation given.
Radius RadiusWith(const ColumnData& col, std::size_t i, const AnalysisParams& a, float spacing) {
    const PlanePoint p = col.p[i];
    const float dz = p.z - col.sensor_z;
    const float r = std::sqrt(p.s * p.s + dz * dz);
    const float eps = std::max(a.eps_min + a.eps_per_metre * r, a.eps_beams * r * spacing);
    return {eps, eps};
}

}  // namespace

Radius RadiusOf(const ColumnData& col, std::size_t i, const AnalysisParams& a) {
    return RadiusWith(col, i, a, col.SpacingAt(col.elevation[i]));
}

namespace {

// The member positions ordered by the members' elevation, ties by position (what a stable sort
// gives). From the order the points arrived in, where known: a ring scanner's beams come in
// order, so a budgeted insertion sort of (elevation, position) keys, one integer each, has
// little to do; past its budget, or without that order, the general sort.
void ByElevation(ColumnData* col, const std::vector<std::uint32_t>& members,
                 const std::vector<std::uint32_t>& position, std::vector<std::uint32_t>* order) {
    const std::size_t n = members.size();
    const std::vector<float>& e = col->elevation;
    const auto by_value = [&](std::uint32_t x, std::uint32_t y) {
        return e[members[x]] < e[members[y]];
    };
    order->resize(n);
    if (col->arrival.size() != col->size()) {
        for (std::size_t k = 0; k < n; ++k) (*order)[k] = static_cast<std::uint32_t>(k);
        QuantisedSortBy(
            order, &col->neighbour_scratch, [&](std::uint32_t x) { return e[members[x]]; },
            by_value);
        return;
    }
    std::vector<std::uint64_t>& keys = col->key_scratch;
    keys.resize(n);
    std::size_t k = 0;
    for (std::uint32_t i : col->arrival) {
        if (col->IsAbove(i)) keys[k++] = (std::uint64_t{FloatOrderKey(e[i])} << 32U) | position[i];
    }
    const auto less = [](std::uint64_t x, std::uint64_t y) { return x < y; };
    if (n > 1 && keys.front() > keys.back()) std::reverse(keys.begin(), keys.end());
    if (!InsertionSort(keys.data(), n, less, 2 * n + 16)) {
        QuantisedSortBy(
            &keys, &col->key_sort_scratch,
            [&](std::uint64_t x) { return e[members[static_cast<std::uint32_t>(x)]]; }, less);
    }
    for (k = 0; k < n; ++k) (*order)[k] = static_cast<std::uint32_t>(keys[k]);
}

// Links members hit by neighbouring beams (consecutive in elevation; `order` holds the member
// positions by elevation) on a level surface: |dz| within eps and |ds| within 1.2 bare-ground
// gaps at their height (at most 3 eps). A rock's top or a branch seen at a grazing angle is
// sampled that sparsely along s.
void LinkGrazing(ColumnData* col, const std::vector<std::uint32_t>& members,
                 const std::vector<std::uint32_t>& order, Forest* forest,
                 std::vector<std::uint8_t>* linked) {
    // (Through pointers taken once: to the compiler, each byte stored in `linked` could change
    // the vectors themselves.)
    const PlanePoint* const pts = col->p.data();
    const Radius* const radius = col->radius.data();
    const std::uint32_t* const member = members.data();
    const std::uint32_t* const by_e = order.data();
    std::uint8_t* const link = linked->data();
    const std::size_t n = order.size();
    for (std::size_t k = 1; k < n; ++k) {
        const std::uint32_t u = by_e[k - 1];
        const std::uint32_t v = by_e[k];
        const PlanePoint p = pts[member[u]];
        const PlanePoint q = pts[member[v]];
        const float eps = std::max(radius[member[u]].eps, radius[member[v]].eps);
        const float ds = std::abs(q.s - p.s);
        if (std::abs(q.z - p.z) > eps || ds <= eps) continue;  // DBSCAN has judged those
        const float gap = col->BareGap(std::min(p.s, q.s), col->sensor_z - std::max(p.z, q.z));
        if (ds > std::min(3.0F * eps, 1.2F * gap)) continue;
        forest->Join(u, v);
        link[u] = link[v] = 1;
    }
}

// Cluster ids by first appearance along s; points never linked are noise.
int Number(const std::vector<std::uint32_t>& members, Forest* forest,
           const std::vector<std::uint8_t>& linked, std::vector<std::int32_t>* id) {
    std::vector<std::int32_t> root_id(members.size(), -1);
    int clusters = 0;
    for (std::size_t m = 0; m < members.size(); ++m) {
        if (!linked[m]) continue;
        std::int32_t& r = root_id[forest->Find(static_cast<std::uint32_t>(m))];
        if (r < 0) r = clusters++;
        (*id)[members[m]] = r;
    }
    return clusters;
}

// minPts <= 2, where every point is core and DBSCAN's clusters are the connected components
// of "q lies in p's neighbourhood or p in q's". The members are binned into square cells whose
// diagonal is below the smallest radius, so a cell's points are neighbours of each other and
// join at once; each cell then scans the cells within its points' radii whose component is not
// yet its own, and stops at the first pair of points that link. The components, and so the
// cluster ids, are exactly those of the pairwise scan (a test holds the two equal), at a cost
// that no longer grows with the square of a wall's returns.
class CellLinker {
public:
    // Returns false, having done nothing, when the cells would not fit their index. `forest`
    // comes fresh: every member its own root.
    bool Link(const ColumnData& col, const std::vector<std::uint32_t>& members, Forest* forest,
              std::vector<std::uint8_t>* linked) {
        const std::size_t n = members.size();
        if (n < 2) return true;
        float smallest = std::numeric_limits<float>::infinity();
        float s0 = smallest;
        float z0 = smallest;
        float s1 = -smallest;
        float z1 = -smallest;
        for (std::uint32_t m : members) {
            smallest = std::min({smallest, col.radius[m].s, col.radius[m].eps});
            s0 = std::min(s0, col.p[m].s);
            s1 = std::max(s1, col.p[m].s);
            z0 = std::min(z0, col.p[m].z);
            z1 = std::max(z1, col.p[m].z);
        }
        // A cell's diagonal stays below every radius, with a margin for rounding.
        cell_ = static_cast<double>(smallest) * 0.7071 * 0.999;
        // (Strips are indexed directly, so their number stays proportional to the points.)
        const double strips_max = 8.0 * static_cast<double>(n) + 1024.0;
        if (!(cell_ > 0.0) || (s1 - s0) / cell_ > strips_max || (z1 - z0) / cell_ > kMaxRow) {
            return false;
        }
        inv_cell_ = 1.0 / cell_;
        s0_ = s0;
        z0_ = z0;
        rows_ = static_cast<std::uint64_t>(Row(z1, z0_)) + 1;
        entries_.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
            const PlanePoint q = col.p[members[k]];
            entries_[k] = {Pack(Row(q.s, s0_), Row(q.z, z0_)), static_cast<std::uint32_t>(k)};
        }
        // By key, ties by position (entries_ start in position order and the sorts are stable).
        if (Pack(Row(s1, s0_), 0) + rows_ <= 0xffffffffULL) {
            RadixSortBy(&entries_, &entry_scratch_,
                        [](const Entry& x) { return static_cast<std::uint32_t>(x.key); });
        } else {
            std::stable_sort(entries_.begin(), entries_.end(),
                             [](const Entry& x, const Entry& y) { return x.key < y.key; });
        }
        // Cells: runs of one key; each cell's points join its first.
        // (Written by index: push_back's growth check costs more.)
        cell_key_.resize(n);
        cell_begin_.resize(n + 1);
        std::size_t cells = 0;
        for (std::size_t k = 0; k < n; ++k) {
            if (cells == 0 || cell_key_[cells - 1] != entries_[k].key) {
                cell_key_[cells] = entries_[k].key;
                cell_begin_[cells++] = k;
            }
        }
        cell_key_.resize(cells);
        cell_begin_[cells] = n;
        cell_begin_.resize(cells + 1);
        // The first cell of every strip (cells are sorted by strip, then row).
        const auto strips = static_cast<std::size_t>(cell_key_.back() / rows_) + 1;
        strip_first_.assign(strips + 1, cell_key_.size());
        for (std::size_t c = cell_key_.size(); c-- > 0;) {
            strip_first_[static_cast<std::size_t>(cell_key_[c] / rows_)] = c;
        }
        for (std::size_t k = strips; k-- > 0;) {
            strip_first_[k] = std::min(strip_first_[k], strip_first_[k + 1]);
        }
        {
            // (Through pointers taken once: to the compiler, each byte stored in `linked` could
            // change the vectors themselves.)
            // The forest is fresh and the cells disjoint, so every point is still a root and
            // joining it to its cell's first is setting its parent: the trees Join builds.
            const std::size_t* const begin = cell_begin_.data();
            const Entry* const entry = entries_.data();
            std::uint8_t* const link = linked->data();
            std::uint32_t* const parent = forest->parent.data();
            for (std::size_t c = 0; c < cells; ++c) {
                if (begin[c + 1] - begin[c] < 2) continue;
                const std::uint32_t first = entry[begin[c]].pos;
                for (std::size_t k = begin[c]; k < begin[c + 1]; ++k) {
                    parent[entry[k].pos] = first;
                    link[entry[k].pos] = 1;
                }
            }
        }
        // Each cell scans the cells within its points' radii that are not yet in its component,
        // testing its points against theirs until one pair links.
        for (std::size_t own = 0; own < cells; ++own) {
            float s_lo = std::numeric_limits<float>::infinity();
            float s_hi = -s_lo;
            float z_lo = s_lo;
            float z_hi = -s_lo;
            for (std::size_t k = cell_begin_[own]; k < cell_begin_[own + 1]; ++k) {
                const std::uint32_t i = members[entries_[k].pos];
                const PlanePoint c = col.p[i];
                const Radius e = col.radius[i];
                s_lo = std::min(s_lo, c.s - e.s);
                s_hi = std::max(s_hi, c.s + e.s);
                z_lo = std::min(z_lo, c.z - e.eps);
                z_hi = std::max(z_hi, c.z + e.eps);
            }
            const std::int64_t cs_lo = std::max<std::int64_t>(Row(s_lo, s0_), 0);
            const std::int64_t cs_hi =
                std::min<std::int64_t>(Row(s_hi, s0_), static_cast<std::int64_t>(strips) - 1);
            const std::int64_t cz_lo = std::max<std::int64_t>(Row(z_lo, z0_), 0);
            const std::int64_t cz_hi =
                std::min<std::int64_t>(Row(z_hi, z0_), static_cast<std::int64_t>(rows_) - 1);
            const std::uint32_t head = entries_[cell_begin_[own]].pos;
            std::uint32_t mine = forest->Find(head);
            for (std::int64_t cs = cs_lo; cs <= cs_hi; ++cs) {
                const std::uint64_t hi = Pack(cs, cz_hi);
                const auto strip = static_cast<std::size_t>(cs);
                const auto strip_end =
                    cell_key_.begin() + static_cast<std::ptrdiff_t>(strip_first_[strip + 1]);
                auto it = std::lower_bound(
                    cell_key_.begin() + static_cast<std::ptrdiff_t>(strip_first_[strip]), strip_end,
                    Pack(cs, cz_lo));
                for (; it != strip_end && *it <= hi; ++it) {
                    const auto other = static_cast<std::size_t>(it - cell_key_.begin());
                    if (other == own || mine == forest->Find(entries_[cell_begin_[other]].pos)) {
                        continue;
                    }
                    if (LinkPair(col, members, own, other, forest, linked)) {
                        mine = forest->Find(head);
                    }
                }
            }
        }
        return true;
    }

private:
    // Links the first pair of points of cells a and b that are neighbours, if any.
    bool LinkPair(const ColumnData& col, const std::vector<std::uint32_t>& members, std::size_t a,
                  std::size_t b, Forest* forest, std::vector<std::uint8_t>* linked) const {
        for (std::size_t j = cell_begin_[a]; j < cell_begin_[a + 1]; ++j) {
            const std::uint32_t u = entries_[j].pos;
            const PlanePoint pu = col.p[members[u]];
            const Radius eu = col.radius[members[u]];
            for (std::size_t k = cell_begin_[b]; k < cell_begin_[b + 1]; ++k) {
                const std::uint32_t v = entries_[k].pos;
                const PlanePoint pv = col.p[members[v]];
                if (!InNeighbourhood(pu, eu, pv) &&
                    !InNeighbourhood(pv, col.radius[members[v]], pu)) {
                    continue;
                }
                forest->Join(u, v);
                (*linked)[u] = (*linked)[v] = 1;
                return true;
            }
        }
        return false;
    }

    struct Entry {
        std::uint64_t key;
        std::uint32_t pos;
    };
    static constexpr std::int64_t kMaxRow = (std::int64_t{1} << 30) - 1;
    // The cell row of v; below the origin it is -1 (an empty row), far beyond it kMaxRow + 1.
    std::int64_t Row(float v, double origin) const {
        const double r = (static_cast<double>(v) - origin) * inv_cell_;
        if (r < 0.0) return -1;
        if (r > static_cast<double>(kMaxRow + 1)) return kMaxRow + 1;
        return static_cast<std::int64_t>(r);  // floor, as r >= 0
    }
    // Cells ordered by strip, then row; cz within [0, rows_).
    std::uint64_t Pack(std::int64_t cs, std::int64_t cz) const {
        return static_cast<std::uint64_t>(cs) * rows_ + static_cast<std::uint64_t>(cz);
    }

    double cell_ = 1.0;
    double inv_cell_ = 1.0;
    std::uint64_t rows_ = 1;  // cell rows across the column's z range
    double s0_ = 0.0;
    double z0_ = 0.0;
    std::vector<Entry> entries_;
    std::vector<Entry> entry_scratch_;
    std::vector<std::uint64_t> cell_key_;
    std::vector<std::size_t> cell_begin_;
    std::vector<std::size_t> strip_first_;
};

}  // namespace

int RangeDbscan(ColumnData* col, const AnalysisParams& a) {
    return RangeDbscan(col, a, DbscanMethod::kAuto);
}

int RangeDbscan(ColumnData* col, const AnalysisParams& a, DbscanMethod method) {
    std::vector<std::int32_t>& id = col->cluster;
    std::fill(id.begin(), id.end(), -1);
    col->radius.resize(col->size());
    std::vector<std::uint32_t>& members = col->index_scratch;    // above-ground points, by s
    std::vector<std::uint32_t>& position = col->member_scratch;  // of each among the members
    members.resize(col->size());  // (written by index: push_back's growth check costs more)
    position.resize(col->size());
    std::size_t count = 0;
    for (std::size_t i = 0; i < col->size(); ++i) {
        if (!col->IsAbove(i)) continue;
        position[i] = static_cast<std::uint32_t>(count);
        members[count++] = static_cast<std::uint32_t>(i);
    }
    members.resize(count);
    // The radii by ascending elevation: SpacingAt's look-ups become one sweep along the beams.
    std::vector<std::uint32_t>& order = col->queue_scratch;  // member positions by elevation
    ByElevation(col, members, position, &order);
    SpacingSweep spacing(*col);
    for (std::uint32_t m : order) {
        const std::uint32_t i = members[m];
        col->radius[i] = RadiusWith(*col, i, a, spacing.At(col->elevation[i]));
    }
    const std::size_t n = members.size();
    Forest forest;
    forest.Reset(n);
    std::vector<std::uint8_t>& linked = col->byte_scratch;
    linked.assign(n, 0);
    thread_local CellLinker linker;
    if (method == DbscanMethod::kAuto && a.min_points <= 2 &&
        linker.Link(*col, members, &forest, &linked)) {
        LinkGrazing(col, members, order, &forest, &linked);
        return Number(members, &forest, linked, &id);
    }
    StripIndex index;
    index.Build(*col, members, a.eps_min);
    // Core points have min_points - 1 neighbours; with min_points <= 2 every linked point is.
    std::vector<std::uint8_t> core(n, 1);
    if (a.min_points > 2) {
        for (std::size_t m = 0; m < n; ++m) {
            int count = 1;
            ForNeighbours(*col, members, index, m, [&count](std::uint32_t) { ++count; });
            core[m] = count >= a.min_points ? 1 : 0;
        }
    }
    for (std::size_t m = 0; m < n; ++m) {
        if (!core[m]) continue;
        ForNeighbours(*col, members, index, m, [&](std::uint32_t k) {
            if (!core[k] && linked[k]) return;  // a border point already claimed
            forest.Join(static_cast<std::uint32_t>(m), k);
            linked[m] = linked[k] = 1;
        });
    }
    LinkGrazing(col, members, order, &forest, &linked);
    return Number(members, &forest, linked, &id);
}

}  // namespace undergrowth::scan
