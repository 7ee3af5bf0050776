#include "undergrowth/sensors/sector_map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace undergrowth::sensors {
namespace {

constexpr double kPi = 3.14159265358979323846;

double WrapAngle(double a) {
    while (a > kPi) a -= 2.0 * kPi;
    while (a < -kPi) a += 2.0 * kPi;
    return a;
}

void Prepare(const SectorRegion& r, bool critical, SectorMap* m) {
    const auto n = static_cast<std::size_t>(r.Sectors());
    m->name = critical ? r.name + "/critical" : r.name;
    m->kind = r.kind;
    m->critical_only = critical;
    m->distance.assign(n, std::numeric_limits<float>::infinity());
    m->rating.assign(n, 0.0F);
    m->type.assign(n, 0);
    m->count.assign(n, 0);
    m->angle.clear();
    m->centre_x.clear();
    m->centre_y.clear();
    if (r.kind == SectorKind::kPolar) {
        for (std::size_t k = 0; k < n; ++k) {
            m->angle.push_back(
                static_cast<float>(r.heading - 0.5 * r.fov + (k + 0.5) * r.sector_width));
        }
        return;
    }
    for (int i = 0; i < r.nx; ++i) {
        for (int j = 0; j < r.ny; ++j) {
            m->centre_x.push_back(static_cast<float>(r.x0 + (i + 0.5) * (r.x1 - r.x0) / r.nx));
            m->centre_y.push_back(static_cast<float>(r.y0 + (j + 0.5) * (r.y1 - r.y0) / r.ny));
        }
    }
}

// The region's bounding box in the vehicle frame.
void Bounds(const SectorRegion& r, double* x0, double* x1, double* y0, double* y1) {
    if (r.kind == SectorKind::kCartesian) {
        *x0 = r.x0, *x1 = r.x1, *y0 = r.y0, *y1 = r.y1;
        return;
    }
    // The sector's own box: its apex, the two ends of its arc, and the arc's extreme points
    // in x and y where the field of view holds them (a 180 degree front map spans half the
    // disc's box).
    *x0 = *x1 = r.origin_x;
    *y0 = *y1 = r.origin_y;
    auto take = [&](double a) {
        const double x = r.origin_x + r.range * std::cos(a);
        const double y = r.origin_y + r.range * std::sin(a);
        *x0 = std::min(*x0, x), *x1 = std::max(*x1, x);
        *y0 = std::min(*y0, y), *y1 = std::max(*y1, y);
    };
    // The arc runs over [lo, lo + fov] with lo wrapped into [-pi, pi] (a heading may be given
    // turns away) and fov at most 2 pi: within [-pi, 3 pi].
    const double lo = WrapAngle(r.heading - 0.5 * r.fov);
    take(lo);
    take(lo + r.fov);
    for (int k = -2; k <= 6; ++k) {  // every multiple of 90 degrees on the arc
        const double a = 0.5 * kPi * k;
        if (a >= lo && a <= lo + r.fov) take(a);
    }
    // Rounding at the arc's ends must not cut off a field SectorOf keeps.
    const double margin = 1e-6 * (1.0 + r.range);
    *x0 -= margin, *x1 += margin, *y0 -= margin, *y1 += margin;
}

void Offer(SectorMap* m, int k, float distance, const memory::FieldSummary& f) {
    const auto i = static_cast<std::size_t>(k);
    ++m->count[i];
    if (distance < m->distance[i] || (distance == m->distance[i] && f.rating > m->rating[i])) {
        m->distance[i] = distance;
        m->rating[i] = f.rating;
        m->type[i] = static_cast<std::uint8_t>(f.type);
    }
}

}  // namespace

int SectorRegion::Sectors() const {
    // In double and clamped, so even a region CheckRegion rejects never overflows an int.
    const double n = kind == SectorKind::kCartesian ? static_cast<double>(nx) * ny
                                                    : std::round(fov / sector_width);
    if (!(n >= 1.0)) return 1;
    return static_cast<int>(std::min(n, static_cast<double>(kMaxSectors)));
}

std::string CheckRegion(const SectorRegion& r) {
    const std::string who = "regions: '" + r.name + "' ";
    for (double v : {r.origin_x, r.origin_y, r.heading, r.fov, r.sector_width, r.range, r.x0, r.x1,
                     r.y0, r.y1}) {
        if (!std::isfinite(v)) return who + "has a non-finite value";
    }
    double sectors = 0.0;
    if (r.kind == SectorKind::kPolar) {
        if (!(r.range > 0.0 && r.fov > 0.0 && r.sector_width > 0.0)) {
            return who + "has an empty extent (range, fov and sector_width must be > 0)";
        }
        if (r.fov > 2.0 * kPi + 1e-9) return who + "has a fov over 360 degrees";
        sectors = std::round(r.fov / r.sector_width);
    } else {
        if (!(r.x1 > r.x0 && r.y1 > r.y0 && r.nx >= 1 && r.ny >= 1)) {
            return who + "has an empty extent (needs x1 > x0, y1 > y0, nx >= 1, ny >= 1)";
        }
        sectors = static_cast<double>(r.nx) * r.ny;
    }
    if (sectors > kMaxSectors) {
        std::ostringstream os;
        os << who << "has " << sectors << " sectors, at most " << kMaxSectors;
        return os.str();
    }
    return {};
}

std::vector<SectorRegion> DefaultRegions(const Config& c) {
    const VehicleParams& v = c.vehicle;
    const SensorParams& s = c.sensors;
    const double deg = kPi / 180.0;
    std::vector<SectorRegion> out;
    SectorRegion front;
    front.name = "front";
    front.kind = SectorKind::kPolar;
    front.origin_x = v.front_x;
    front.fov = s.polar_fov_deg * deg;
    front.sector_width = s.polar_sector_deg * deg;
    front.range = s.polar_range;
    out.push_back(front);
    SectorRegion lanes;
    lanes.name = "lanes";
    lanes.kind = SectorKind::kCartesian;
    lanes.x0 = v.front_x;
    lanes.x1 = v.front_x + s.lane_length;
    lanes.y0 = -0.5 * s.lanes * s.lane_width;
    lanes.y1 = -lanes.y0;
    lanes.nx = 1;
    lanes.ny = s.lanes;
    out.push_back(lanes);
    for (int side : {1, -1}) {
        SectorRegion r;
        r.name = side > 0 ? "left" : "right";
        r.kind = SectorKind::kCartesian;
        r.x0 = v.RearX();
        r.x1 = v.front_x;
        r.y0 = side > 0 ? v.HalfWidth() : -v.HalfWidth() - s.side_width;
        r.y1 = side > 0 ? v.HalfWidth() + s.side_width : -v.HalfWidth();
        r.nx = s.side_cells;
        r.ny = 1;
        out.push_back(r);
    }
    SectorRegion rear;
    rear.name = "rear";
    rear.kind = SectorKind::kCartesian;
    rear.x0 = v.RearX() - s.rear_length;
    rear.x1 = v.RearX();
    rear.y0 = -v.HalfWidth() - 0.5;
    rear.y1 = v.HalfWidth() + 0.5;
    rear.nx = 1;
    rear.ny = s.rear_lanes;
    out.push_back(rear);
    return out;
}

int SectorOf(const SectorRegion& r, double x, double y) {
    if (r.kind == SectorKind::kCartesian) {
        if (x < r.x0 || x >= r.x1 || y < r.y0 || y >= r.y1) return -1;
        const int i = std::min(r.nx - 1, static_cast<int>((x - r.x0) / (r.x1 - r.x0) * r.nx));
        const int j = std::min(r.ny - 1, static_cast<int>((y - r.y0) / (r.y1 - r.y0) * r.ny));
        return i * r.ny + j;
    }
    const double dx = x - r.origin_x;
    const double dy = y - r.origin_y;
    if (dx * dx + dy * dy > r.range * r.range) return -1;
    const double b = WrapAngle(std::atan2(dy, dx) - r.heading) + 0.5 * r.fov;
    if (b < 0.0 || b >= r.fov) return -1;
    return std::min(r.Sectors() - 1, static_cast<int>(b / r.sector_width));
}

double FootprintDistance(const VehicleParams& v, double x, double y) {
    const double dx = std::max({v.RearX() - x, 0.0, x - v.front_x});
    const double dy = std::max({-v.HalfWidth() - y, 0.0, y - v.HalfWidth()});
    return std::hypot(dx, dy);
}

void FillSectorMaps(const memory::GridMap& map, const Pose& world_T_vehicle,
                    const VehicleParams& vehicle, const SectorRegion& region, SectorMap* all,
                    SectorMap* critical) {
    Prepare(region, false, all);
    Prepare(region, true, critical);
    if (!map.Placed()) return;
    const double yaw = world_T_vehicle.Yaw();
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double tx = world_T_vehicle.t[0], ty = world_T_vehicle.t[1];
    // The fields inside the region's bounding box, turned into the world.
    double bx0, bx1, by0, by1;
    Bounds(region, &bx0, &bx1, &by0, &by1);
    double wx0 = 1e30, wx1 = -1e30, wy0 = 1e30, wy1 = -1e30;
    for (double bx : {bx0, bx1}) {
        for (double by : {by0, by1}) {
            const double wx = tx + c * bx - s * by, wy = ty + s * bx + c * by;
            wx0 = std::min(wx0, wx), wx1 = std::max(wx1, wx);
            wy0 = std::min(wy0, wy), wy1 = std::max(wy1, wy);
        }
    }
    const double res = map.Resolution();
    const Vec3 o = map.Origin();
    const int c0 = std::max(0, static_cast<int>(std::floor((wx0 - o.x) / res)));
    const int c1 = std::min(map.Size() - 1, static_cast<int>(std::floor((wx1 - o.x) / res)));
    const int r0 = std::max(0, static_cast<int>(std::floor((wy0 - o.y) / res)));
    const int r1 = std::min(map.Size() - 1, static_cast<int>(std::floor((wy1 - o.y) / res)));
    // Per row, only the columns whose centres can lie inside the region's box turned into the
    // world: the box's two slabs clip the row's line (a yawed box fills half its world-aligned
    // bounding box), widened by a field for rounding; SectorOf decides on each field.
    auto clip = [](double a, double b, double lo, double hi, double* t0, double* t1) {
        // {t : lo <= a + b t <= hi} intersected into [t0, t1]
        if (std::abs(b) < 1e-12) {
            if (a < lo || a > hi) *t1 = -1e300;
            return;
        }
        double u = (lo - a) / b;
        double v = (hi - a) / b;
        if (u > v) std::swap(u, v);
        *t0 = std::max(*t0, u);
        *t1 = std::min(*t1, v);
    };
    for (int r = r0; r <= r1; ++r) {
        const double wy = o.y + (r + 0.5) * res;
        // The row's field centres: wx = o.x + (col + 0.5) res; in the vehicle frame
        // vx = c (wx - tx) + s (wy - ty), vy = -s (wx - tx) + c (wy - ty).
        const double ax = o.x + 0.5 * res - tx;
        double t0 = c0;
        double t1 = c1;
        clip(c * ax + s * (wy - ty), c * res, bx0, bx1, &t0, &t1);
        clip(-s * ax + c * (wy - ty), -s * res, by0, by1, &t0, &t1);
        if (!(t1 >= t0)) continue;
        const int first = std::max(c0, static_cast<int>(std::floor(t0)) - 1);
        const int last = std::min(c1, static_cast<int>(std::ceil(t1)) + 1);
        for (int col = first; col <= last; ++col) {
            // The cheap tests first: any object part (ground alone summarises to kNone), then
            // inside a sector, and only then the field's summary (its objects' effective
            // types), which costs the most.
            const memory::Index idx{r, col};
            const memory::Field& field = map.At(idx);
            if (std::all_of(field.parts.begin(), field.parts.end(),
                            [](const memory::ObjectPart& p) { return p.Empty(); })) {
                continue;
            }
            const Vec3 w = map.CentreOf(idx);
            const double vx = c * (w.x - tx) + s * (w.y - ty);
            const double vy = -s * (w.x - tx) + c * (w.y - ty);
            const int k = SectorOf(region, vx, vy);
            if (k < 0) continue;
            const memory::FieldSummary f = map.Summary(idx);
            if (f.type == Obstacle::kNone || f.type == Obstacle::kHarmlessOverhang) continue;
            const auto d = static_cast<float>(FootprintDistance(vehicle, vx, vy));
            Offer(all, k, d, f);
            if (IsCritical(f.type)) Offer(critical, k, d, f);
        }
    }
}

}  // namespace undergrowth::sensors
