#include "undergrowth/scan/clustering.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace undergrowth::scan {
namespace {

struct ClusterInfo {
    float s_min = 1e30F;  // [m] extent along the column
    float s_max = -1e30F;
    float z_min = 1e30F;  // [m] lowest point
    float d_min = 1e30F;  // [m] lowest height over ground
    float eps = 0.0F;     // [m] largest radius of its points
    bool far = false;
    bool near = false;
    bool sky = false;
    bool ground_contact = false;
    int judged = 0;    // NEAR and FAR points
    int flexible = 0;  // of which showed penetration
    float top = 0.0F;  // [m] highest point over ground (NEAR/FAR)
};

// The neighbourhood of a point: a radius that grows with range, stretched along s up to the
// gap neighbouring beams leave on a level surface at the point's height (a rock's top or a
// branch seen at a grazing angle is sampled that sparsely), at most three radii.
struct Radius {
    float eps;  // [m] across
    float s;    // [m] along the column
};

Radius Eps(const ColumnData& col, std::size_t i, const AnalysisParams& a) {
    const PlanePoint p = col.p[i];
    const float r = std::hypot(p.s, p.z - col.sensor_z);
    const float spacing = col.SpacingAt(std::atan2(p.z - col.sensor_z, p.s));
    const float eps = std::max(a.eps_min + a.eps_per_metre * r, a.eps_beams * r * spacing);
    const float gap = col.BareGap(p.s, col.sensor_z - p.z);
    return {eps, std::max(eps, std::min(3.0F * eps, 1.2F * gap))};
}

// Indices of points within the neighbourhood of point i (by s-window on the sorted column).
template <class Keep, class Visit>
void ForNeighbours(const ColumnData& col, std::size_t i, Radius e, Keep keep, Visit visit) {
    const PlanePoint c = col.p[i];
    auto inside = [&](std::size_t j) {
        const float ds = (col.p[j].s - c.s) / e.s;
        const float dz = (col.p[j].z - c.z) / e.eps;
        return ds * ds + dz * dz <= 1.0F;
    };
    for (std::size_t j = i; j-- > 0 && c.s - col.p[j].s <= e.s;) {
        if (keep(j) && inside(j)) visit(j);
    }
    for (std::size_t j = i + 1; j < col.size() && col.p[j].s - c.s <= e.s; ++j) {
        if (keep(j) && inside(j)) visit(j);
    }
}

Obstacle TypeOf(const ClusterInfo& c, std::uint8_t flags, PointClass cls, const AnalysisParams& a) {
    if (cls == PointClass::kSky) return Obstacle::kHarmlessOverhang;
    if (c.far && c.ground_contact && c.sky) return Obstacle::kInsurmountable;
    // Standalone or sky-touching: overhanging, unless it reaches below the bumper's top edge,
    // where the bumper meets it and may test it like anything standing on the ground.
    if (c.far && !c.ground_contact && c.d_min > a.bumper_top) return Obstacle::kOverhanging;
    const float share = a.flexible_share;
    if ((flags & kFlagSolid) != 0) return Obstacle::kTactile;
    const bool flexible = c.judged > 0 && c.flexible >= share * static_cast<float>(c.judged);
    return flexible ? Obstacle::kVegetation : Obstacle::kTactile;
}

}  // namespace

int ClusterAndJudge(ColumnData* col, const AnalysisParams& a) {
    const std::size_t n = col->size();
    std::vector<std::int32_t>& id = col->cluster;
    std::fill(id.begin(), id.end(), -1);
    auto above = [col](std::size_t j) { return col->IsAbove(j); };
    // DBSCAN: -1 unvisited / noise, >= 0 cluster.
    std::vector<std::uint8_t> visited(n, 0);
    std::vector<std::size_t> queue;
    std::vector<std::size_t> nb;
    std::vector<ClusterInfo> info;
    for (std::size_t i = 0; i < n; ++i) {
        if (!above(i) || visited[i]) continue;
        visited[i] = 1;
        nb.clear();
        ForNeighbours(*col, i, Eps(*col, i, a), above, [&nb](std::size_t j) { nb.push_back(j); });
        if (static_cast<int>(nb.size()) + 1 < a.min_points) continue;  // noise, for now
        const auto c = static_cast<std::int32_t>(info.size());
        info.emplace_back();
        id[i] = c;
        queue.assign(nb.begin(), nb.end());
        for (std::size_t q = 0; q < queue.size(); ++q) {
            const std::size_t j = queue[q];
            if (id[j] < 0) id[j] = c;  // border or core
            if (visited[j]) continue;
            visited[j] = 1;
            nb.clear();
            ForNeighbours(*col, j, Eps(*col, j, a), above,
                          [&nb](std::size_t k) { nb.push_back(k); });
            if (static_cast<int>(nb.size()) + 1 >= a.min_points) {
                queue.insert(queue.end(), nb.begin(), nb.end());
            }
        }
    }
    // The column's top beam: a solid that fills it may reach higher than the sensor sees, so
    // it counts as touching the sky (a trunk seen by an HDL-64, whose top beam is +2 deg).
    float top_elevation = -10.0F;
    for (std::size_t i = 0; i < n; ++i) top_elevation = std::max(top_elevation, col->Elevation(i));
    const float fov_top = top_elevation - 0.5F * col->SpacingAt(top_elevation);
    // Only a return above the horizon can be the top of the field of view: every sensor model
    // looks at least that high, so the beams above a lower top return saw nothing.
    const bool fills_fov = top_elevation >= 0.0F && top_elevation < 1.2F;
    // Contacts and evidence per cluster.
    auto ground = [col](std::size_t j) { return col->cls[j] == PointClass::kGround; };
    for (std::size_t i = 0; i < n; ++i) {
        if (id[i] < 0) continue;
        ClusterInfo& c = info[static_cast<std::size_t>(id[i])];
        switch (col->cls[i]) {
            case PointClass::kSky:
                c.sky = true;
                continue;
            case PointClass::kNearGround:
                c.near = true;
                c.ground_contact = true;
                break;
            default:
                c.far = true;
                if (col->Elevation(i) >= fov_top && fills_fov) c.sky = true;
                break;
        }
        ++c.judged;
        c.s_min = std::min(c.s_min, col->p[i].s);
        c.s_max = std::max(c.s_max, col->p[i].s);
        c.z_min = std::min(c.z_min, col->p[i].z);
        c.d_min = std::min(c.d_min, col->height[i]);
        c.eps = std::max(c.eps, Eps(*col, i, a).eps);
        c.flexible += (col->flags[i] & kFlagFlexible) != 0 ? 1 : 0;
        c.top = std::max(c.top, col->height[i]);
        if (!c.ground_contact) {
            ForNeighbours(*col, i, Eps(*col, i, a), ground,
                          [&c](std::size_t) { c.ground_contact = true; });
        }
    }
    // A far-ground cluster resting on other above-ground returns (grass tops over grass) has
    // ground contact through them; only one with nothing beneath it overhangs.
    for (std::size_t c = 0; c < info.size(); ++c) {
        ClusterInfo& ci = info[c];
        if (!ci.far || ci.ground_contact) continue;
        auto first = std::lower_bound(col->p.begin(), col->p.end(), ci.s_min - ci.eps,
                                      [](const PlanePoint& p, float v) { return p.s < v; });
        for (auto k = static_cast<std::size_t>(first - col->p.begin());
             k < n && col->p[k].s <= ci.s_max + ci.eps; ++k) {
            if (id[k] != static_cast<std::int32_t>(c) && col->p[k].z < ci.z_min &&
                (col->cls[k] == PointClass::kNearGround || col->cls[k] == PointClass::kFarGround)) {
                ci.ground_contact = true;
                break;
            }
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (id[i] < 0) continue;
        const ClusterInfo& c = info[static_cast<std::size_t>(id[i])];
        col->obstacle[i] = TypeOf(c, col->flags[i], col->cls[i], a);
    }
    // V-C verdicts override the cluster rules.
    auto next = static_cast<std::int32_t>(info.size());
    for (std::size_t i = 0; i < n; ++i) {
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

void RatePoints(ColumnData* col, const AnalysisParams& a) {
    const std::size_t n = col->size();
    // Cluster tops, so every point of one object carries the same rating.
    std::vector<float>& top = col->scratch;
    std::int32_t count = 0;
    for (std::int32_t c : col->cluster) count = std::max(count, c + 1);
    top.assign(static_cast<std::size_t>(count), 0.0F);
    for (std::size_t i = 0; i < n; ++i) {
        const std::int32_t c = col->cluster[i];
        if (c >= 0 && std::isfinite(col->height[i])) {
            top[static_cast<std::size_t>(c)] =
                std::max(top[static_cast<std::size_t>(c)], col->height[i]);
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        const Obstacle o = col->obstacle[i];
        float r = 0.0F;
        if (IsCritical(o)) {
            r = 1.0F;
        } else if (o == Obstacle::kVegetation || o == Obstacle::kTactile) {
            const std::int32_t c = col->cluster[i];
            const float h = c >= 0 ? top[static_cast<std::size_t>(c)] : col->height[i];
            const float rel = std::min(1.0F, std::max(0.0F, h / a.vehicle_height));
            r = o == Obstacle::kVegetation ? 0.10F + 0.35F * rel : 0.50F + 0.45F * rel;
        } else if (o == Obstacle::kNone && col->cls[i] == PointClass::kGround) {
            const float rough = std::sqrt(col->roughness[i]) / a.roughness_ref;
            const float slope = std::abs(col->profile.SlopeAt(col->p[i].s)) / a.tan_climb;
            r = 0.49F * std::min(1.0F, std::max(rough, slope));
        }
        col->rating[i] = r;
    }
}

}  // namespace undergrowth::scan
