#include "undergrowth/scan/clustering.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "undergrowth/scan/dbscan.hpp"

namespace undergrowth::scan {
namespace {

struct ClusterInfo {
    float s_min = 1e30F;  // [m] extent along the column
    float s_max = -1e30F;
    float z_min = 1e30F;  // [m] lowest point
    float d_min = 1e30F;  // [m] lowest height over ground
    float eps = 0.0F;     // [m] largest radius of its points
    bool far = false;
    bool sky = false;
    bool ground_contact = false;
    int judged = 0;       // NEAR and FAR points
    int flexible = 0;     // of which showed penetration
    float e_min = 10.0F;  // [rad] elevation span of its NEAR and FAR returns
    float e_max = -10.0F;
    float trunk_min = 1e30F;  // [m] extent along the column of its trunk (see TypeOf)
    float trunk_max = -1e30F;
    int passed = 0;            // ground returns of beams within the span, beyond its front
    bool permeable = true;     // beam permeability test (or too small to judge)
    float top = -1e30F;        // [m] highest height over ground of any of its returns
    float z_max = -1e30F;      // [m] its highest return
    bool covered = false;      // other structure lies above it (see CoveredAbove)
    bool bush_shaped = false;  // the bush rule may judge it (Describe)
    bool yields = false;       // its returns show penetration (Conclude, last)
    bool bush = false;         // a bush, not a tree (Conclude, last)
};

// The verdicts of TypeOf that depend on the cluster alone, once per cluster rather than per
// point.
void Conclude(const AnalysisParams& a, ClusterInfo* c) {
    c->yields = c->judged > 0 && c->flexible >= a.flexible_share * static_cast<float>(c->judged);
    // A bush, not a tree (cluster.bush_above): its returns show penetration (a trunk's do
    // not), its top lies just over the robot's height, and nothing lies above it (leaves of a
    // canopy over the scrub may be a low crown: they keep the tree rule). The beam
    // permeability test does not judge it: beams aimed above the horizon that pass it find no
    // ground beyond. It is judged as structure on the ground: mostly TACTILE, for the bumper.
    // Describe says where the rule may judge at all (single vertical scans: bush_shaped).
    c->bush = c->bush_shaped && c->yields;
}

Obstacle TypeOf(const ClusterInfo& c, std::uint8_t flags, PointClass cls, float s, float height,
                const AnalysisParams& a) {
    if (cls == PointClass::kSky) return Obstacle::kHarmlessOverhang;
    // A tree: its trunk (its returns between half the robot's height and SKY, which grass
    // does not reach) and what touches it. Lower returns farther along the column than
    // trunk_reach from the trunk are the grass or scrub around its base that DBSCAN chained
    // to it; they are judged as any structure on the ground below.
    const bool off_trunk = height < a.trunk_from &&
                           (s < c.trunk_min - a.trunk_reach || s > c.trunk_max + a.trunk_reach);
    const bool flexible = c.permeable && c.yields;
    // A bush is not a tree (see Conclude).
    if (c.far && c.ground_contact && c.sky && !off_trunk && !c.bush) {
        return Obstacle::kInsurmountable;
    }
    // Standalone or sky-touching: overhanging, unless it reaches below the bumper's top edge,
    // where the bumper meets it and may test it like anything standing on the ground.
    if (c.far && !c.ground_contact && c.d_min > a.bumper_top) return Obstacle::kOverhanging;
    if ((flags & kFlagSolid) != 0) return Obstacle::kTactile;
    return flexible ? Obstacle::kVegetation : Obstacle::kTactile;
}

// True if a GROUND return lies within point i's neighbourhood; `ground` holds the GROUND
// returns' indices, ascending (so ascending in s).
bool TouchesGround(const ColumnData& col, const std::vector<std::uint32_t>& ground, std::size_t i) {
    const PlanePoint c = col.p[i];
    const Radius e = col.radius[i];
    const float reach = 1.001F * e.s;  // the ellipse test below decides
    auto it = std::lower_bound(ground.begin(), ground.end(), c.s - reach,
                               [&col](std::uint32_t k, float v) { return col.p[k].s < v; });
    for (; it != ground.end() && col.p[*it].s <= c.s + reach; ++it) {
        if (InNeighbourhood(c, e, col.p[*it])) return true;
    }
    return false;
}

// Whether a far-ground cluster rests on other above-ground returns (grass tops over grass):
// ground contact through them. Resting means touching: the returns beneath lie within the
// clustering radius below its bottom, so a branch over grass half a metre lower still
// overhangs. Only one with nothing just beneath it overhangs.
bool RestsOnStructure(const ColumnData& col, const ClusterInfo& c, std::int32_t id) {
    auto first = std::lower_bound(col.p.begin(), col.p.end(), c.s_min - c.eps,
                                  [](const PlanePoint& p, float v) { return p.s < v; });
    for (auto k = static_cast<std::size_t>(first - col.p.begin());
         k < col.size() && col.p[k].s <= c.s_max + c.eps; ++k) {
        const bool below =
            col.cls[k] == PointClass::kNearGround || col.cls[k] == PointClass::kFarGround;
        if (below && col.cluster[k] != id && col.p[k].z < c.z_min &&
            col.p[k].z >= c.z_min - c.eps) {
            return true;
        }
    }
    return false;
}

// Whether the next lower beams (within 2.5 beam gaps below the cluster's lowest return) ended
// in above-ground structure near it, within 1.5 m along the column and no more than the
// clustering radius below its bottom. Then nothing showed free space beneath it: it continues a
// canopy seen from above (grass or bush tops, split from the rest only by the beams' sparse
// sampling along s) and rests on what stopped those beams. Beneath a branch the next beams
// pass on to the ground or to grass well below it.
bool ContinuesStructureBelow(const ColumnData& col, const ClusterInfo& c) {
    constexpr float kNear = 1.5F;  // [m] along the column
    const float lowest = c.e_min - 2.5F * col.SpacingAt(c.e_min);
    // The points are sorted by s: only those within kNear of the cluster along s.
    const auto first = std::lower_bound(col.p.begin(), col.p.end(), c.s_min - kNear,
                                        [](const PlanePoint& p, float v) { return p.s < v; });
    for (auto i = static_cast<std::size_t>(first - col.p.begin());
         i < col.size() && !(col.p[i].s > c.s_max + kNear); ++i) {
        const float e = col.elevation[i];
        if (e >= c.e_min || e < lowest) continue;
        const bool above =
            col.cls[i] == PointClass::kNearGround || col.cls[i] == PointClass::kFarGround;
        if (!above) continue;
        if (col.p[i].z >= c.z_min - c.eps) return true;
    }
    return false;
}

// Whether returns of other structure lie above the cluster's highest return, within its
// extent along the column widened by kNear: beams aimed over it did not pass free.
bool CoveredAbove(const ColumnData& col, const ClusterInfo& c, std::int32_t id) {
    constexpr float kNear = 1.0F;  // [m] along the column
    const auto first = std::lower_bound(col.p.begin(), col.p.end(), c.s_min - kNear,
                                        [](const PlanePoint& p, float v) { return p.s < v; });
    for (auto i = static_cast<std::size_t>(first - col.p.begin());
         i < col.size() && !(col.p[i].s > c.s_max + kNear); ++i) {
        if (col.cluster[i] != id && col.IsAbove(i) && col.p[i].z > c.z_max) return true;
    }
    return false;
}

// Beam permeability of every cluster spanning at least 4 beams: of the beams aimed within its
// elevation span, the share that passed it and reached the ground beyond its front (a ground
// return from such a beam) against those it stopped (its own returns). Grass lets a third
// through; a car, a hedge or a wall next to none. Beams passing beneath a car do not count:
// they are below its span.
void JudgePermeability(const ColumnData& col, const AnalysisParams& a,
                       std::vector<ClusterInfo>* info) {
    for (ClusterInfo& c : *info) {
        if (c.judged == 0) continue;
        const float span = c.e_max - c.e_min;
        if (span < 4.0F * col.SpacingAt(0.5F * (c.e_min + c.e_max))) continue;
        const auto first = std::upper_bound(col.p.begin(), col.p.end(), c.s_min,
                                            [](float v, const PlanePoint& p) { return v < p.s; });
        for (auto i = static_cast<std::size_t>(first - col.p.begin()); i < col.size(); ++i) {
            const float e = col.elevation[i];
            c.passed += col.IsGroundLevel(i) && e >= c.e_min && e <= c.e_max;
        }
        const float share = static_cast<float>(c.passed) / static_cast<float>(c.passed + c.judged);
        c.permeable = share >= a.permeability_min;
    }
}

// Contacts and evidence of every cluster.
std::vector<ClusterInfo> Describe(const ColumnData& col, const AnalysisParams& a, int clusters,
                                  const std::vector<std::uint32_t>& ground) {
    std::vector<ClusterInfo> info(static_cast<std::size_t>(clusters));
    // The column's top beam: a solid that fills it may reach higher than the sensor sees, so it
    // counts as touching the sky (a trunk seen by an HDL-64, whose top beam is +2 deg). Only a
    // return above the horizon can be the top of the field of view: every sensor model looks at
    // least that high, so the beams above a lower top return saw nothing.
    const float top = col.top_elevation;
    const float fov_top = top - 0.5F * col.SpacingAt(top);
    const bool fills_fov = top >= 0.0F && top < 1.2F;
    // The per-point arrays by pointers taken once, each point's values read once: the flags
    // stored into `info` are bytes, which may alias anything, so the compiler would reload the
    // vectors' data pointers after each of them.
    const std::int32_t* const cluster = col.cluster.data();
    const float* const height = col.height.data();
    const PlanePoint* const p = col.p.data();
    const PointClass* const cls = col.cls.data();
    const float* const elevation = col.elevation.data();
    const Radius* const radius = col.radius.data();
    const std::uint8_t* const flags = col.flags.data();
    const float trunk_from = a.trunk_from;
    const std::size_t n = col.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (cluster[i] < 0) continue;
        ClusterInfo& c = info[static_cast<std::size_t>(cluster[i])];
        const float h = height[i];
        const PlanePoint q = p[i];
        const PointClass k = cls[i];
        if (std::isfinite(h)) c.top = std::max(c.top, h);
        c.z_max = std::max(c.z_max, q.z);
        if (k == PointClass::kSky) {
            c.sky = true;
            continue;
        }
        const float e = elevation[i];
        if (k == PointClass::kNearGround) {
            c.ground_contact = true;
        } else {
            c.far = true;
            c.sky |= fills_fov && e >= fov_top;
            if (h >= trunk_from) {
                c.trunk_min = std::min(c.trunk_min, q.s);
                c.trunk_max = std::max(c.trunk_max, q.s);
            }
        }
        ++c.judged;
        c.s_min = std::min(c.s_min, q.s);
        c.s_max = std::max(c.s_max, q.s);
        c.z_min = std::min(c.z_min, q.z);
        c.d_min = std::min(c.d_min, h);
        c.eps = std::max(c.eps, radius[i].eps);
        c.flexible += (flags[i] & kFlagFlexible) != 0 ? 1 : 0;
        c.e_min = std::min(c.e_min, e);
        c.e_max = std::max(c.e_max, e);
        if (!c.ground_contact) c.ground_contact = TouchesGround(col, ground, i);
    }
    for (std::size_t c = 0; c < info.size(); ++c) {
        ClusterInfo& ci = info[c];
        if (ci.far && !ci.ground_contact) {
            ci.ground_contact = RestsOnStructure(col, ci, static_cast<std::int32_t>(c)) ||
                                ContinuesStructureBelow(col, ci);
        }
    }
    for (std::size_t c = 0; c < info.size(); ++c) {
        ClusterInfo& ci = info[c];
        // The bush rule judges single vertical scans only. In a ring scanner's frame the
        // returns of an oblique wall spread along the column as a bush's do, and show the same
        // penetration: on SemanticKITTI the rule took buildings' walls up to 2.2 m for bushes
        // (solid recall 61.7 % -> 33.1 %), so there the paper's tree rule stands.
        if (a.bush_top > 0.0F && !col.ring_frame && ci.sky && ci.far && ci.top < a.bush_top) {
            ci.covered = CoveredAbove(col, ci, static_cast<std::int32_t>(c));
            ci.bush_shaped = !ci.covered;
        }
    }
    JudgePermeability(col, a, &info);
    for (ClusterInfo& ci : info) Conclude(a, &ci);
    return info;
}

}  // namespace

int ClusterAndJudge(ColumnData* col, const AnalysisParams& a) {
    if (col->size() == 0) return 0;
    const int clusters = RangeDbscan(col, a);
    // The GROUND list ComputeRoughness built, when it ran on these classes.
    const std::vector<ClusterInfo> info = Describe(*col, a, clusters, col->ListGround());
    // The cluster rules, then the V-C verdicts that override them; negative regions get
    // clusters of their own (point by point: a point's verdicts need only its predecessor's).
    std::int32_t next = clusters;
    std::vector<std::int32_t>& id = col->cluster;
    for (std::size_t i = 0; i < col->size(); ++i) {
        if (id[i] >= 0) {
            const ClusterInfo& c = info[static_cast<std::size_t>(id[i])];
            col->obstacle[i] =
                TypeOf(c, col->flags[i], col->cls[i], col->p[i].s, col->height[i], a);
        }
        if ((col->flags[i] & kFlagStep) != 0 && col->IsAbove(i) &&
            col->cls[i] != PointClass::kSky) {
            col->obstacle[i] = Obstacle::kStep;
        }
        if ((col->flags[i] & kFlagNegative) != 0 && col->cls[i] != PointClass::kSky) {
            col->obstacle[i] = Obstacle::kNegative;
            const bool continues = i > 0 && col->obstacle[i - 1] == Obstacle::kNegative;
            id[i] = continues ? id[i - 1] : next++;
        }
    }
    return next;
}

}  // namespace undergrowth::scan
