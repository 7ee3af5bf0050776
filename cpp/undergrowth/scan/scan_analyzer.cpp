#include "undergrowth/scan/scan_analyzer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "undergrowth/core/fast_math.hpp"
#include "undergrowth/core/limits.hpp"
#include "undergrowth/core/radix_sort.hpp"
#include "undergrowth/scan/clustering.hpp"
#include "undergrowth/scan/surface.hpp"
#include "undergrowth/scan/terrain.hpp"
#include "undergrowth/scan/vegetation.hpp"

namespace undergrowth::scan {
namespace {

constexpr double kPi = 3.14159265358979323846;

void RequireValid(const Config& config) {
    const std::vector<std::string> errors = Validate(config);
    if (!errors.empty()) throw std::invalid_argument("invalid configuration: " + errors.front());
}

void RequireFinite(const Vec3& v, const char* name) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
        std::ostringstream os;
        os << name << ": must be finite, got (" << v.x << ", " << v.y << ", " << v.z << ")";
        throw std::invalid_argument(os.str());
    }
    if (!InWorld(v.x, v.y, v.z)) {
        std::ostringstream os;
        os << name << ": (" << v.x << ", " << v.y << ", " << v.z << ") is beyond " << kMaxCoordinate
           << " m from the origin";
        throw std::invalid_argument(os.str());
    }
}

// Calls visit(i, x, y, z) for every point, with the element type and the strides resolved
// once per call rather than per coordinate (contiguous float64 and float32 are the common
// layouts).
template <class Visit>
void VisitPoints(const PointsView& v, Visit visit) {
    const bool packed = v.row_stride == 3 && v.col_stride == 1;
    if (v.f64 != nullptr && packed) {
        for (std::size_t i = 0; i < v.n; ++i) {
            const double* p = v.f64 + 3 * i;
            visit(i, p[0], p[1], p[2]);
        }
    } else if (v.f32 != nullptr && packed) {
        for (std::size_t i = 0; i < v.n; ++i) {
            const float* p = v.f32 + 3 * i;
            visit(i, double{p[0]}, double{p[1]}, double{p[2]});
        }
    } else {
        for (std::size_t i = 0; i < v.n; ++i) visit(i, v.At(i, 0), v.At(i, 1), v.At(i, 2));
    }
}

constexpr float kDefaultBeamSpacing = static_cast<float>(0.5 * kPi / 180.0);  // LMS291

}  // namespace

ScanAnalyzer::ScanAnalyzer(const Config& config) : config_(config) {
    RequireValid(config_);
    params_ = AnalysisParams::From(config_);
    azimuth_bins_ = std::max<std::int32_t>(
        1, static_cast<std::int32_t>(std::lround(360.0 / config_.scan.azimuth_bin_deg)));
}

ScanResult ScanAnalyzer::AnalyzeScan(const PointsView& points, const Vec3& sensor) {
    ScanResult out;
    AnalyzeScan(points, sensor, &out);
    return out;
}

ScanResult ScanAnalyzer::AnalyzeCloud(const PointsView& points, const Vec3& sensor,
                                      const ColumnsView* columns) {
    ScanResult out;
    AnalyzeCloud(points, sensor, columns, &out);
    return out;
}

void ScanAnalyzer::SetFootprintPlane(double slope_x, double slope_y) {
    if (!std::isfinite(slope_x) || !std::isfinite(slope_y)) {
        throw std::invalid_argument("footprint plane: slopes must be finite");
    }
    plane_x_ = slope_x;
    plane_y_ = slope_y;
}

void ScanAnalyzer::AnalyzeScan(const PointsView& points, const Vec3& sensor, ScanResult* out) {
    RequireFinite(sensor, "sensor");
    Gather(points, sensor, nullptr, /*single_column=*/true, out);
    ring_frame_ = false;
    if (gathered_.empty()) return;
    AnalyzeColumn(gathered_.data(), gathered_.data() + gathered_.size(), sensor,
                  DirectionFrom::kPoints, out);
}

void ScanAnalyzer::AnalyzeCloud(const PointsView& points, const Vec3& sensor,
                                const ColumnsView* columns, ScanResult* out) {
    RequireFinite(sensor, "sensor");
    if (columns != nullptr && columns->n != points.n) {
        std::ostringstream os;
        os << "column: expected one id per point (" << points.n << "), got " << columns->n;
        throw std::invalid_argument(os.str());
    }
    Gather(points, sensor, columns, /*single_column=*/false, out);
    const DirectionFrom how =
        columns != nullptr ? DirectionFrom::kPoints : DirectionFrom::kBinCentre;
    ring_frame_ = group_begin_.size() - 1 >= kRingColumns;  // (it holds the last group's end)
    for (std::size_t g = 0; g + 1 < group_begin_.size(); ++g) {
        AnalyzeColumn(grouped_.data() + group_begin_[g], grouped_.data() + group_begin_[g + 1],
                      sensor, how, out);
    }
}

// Keeps the usable points, relative to the sensor foot, with their column key: in gathered_
// for a single column, else grouped by ascending key into grouped_, with group_begin_ holding
// the start of every group plus the end.
void ScanAnalyzer::Gather(const PointsView& points, const Vec3& sensor, const ColumnsView* columns,
                          bool single_column, ScanResult* out) {
    const std::size_t n = points.n;
    out->Reset(n);
    next_cluster_ = 0;
    gathered_.clear();
    const double max_h2 = config_.scan.max_range * config_.scan.max_range;
    const double min_r2 = config_.scan.min_range * config_.scan.min_range;
    const double rear = config_.vehicle.RearX();
    const double front = config_.vehicle.front_x;
    const double half_width = config_.vehicle.HalfWidth();
    const bool skip_footprint = config_.scan.ignore_footprint;
    const double bin_scale = azimuth_bins_ / (2.0 * kPi);
    auto usable = [&](double x, double y, double z) {
        if (!InWorld(x, y, z)) return false;  // NaN, inf, or too far for float32: UNKNOWN
        const double dx = x - sensor.x;
        const double dy = y - sensor.y;
        const double dz = z - sensor.z;
        const double h2 = dx * dx + dy * dy;
        if (h2 > max_h2 || h2 + dz * dz < min_r2) return false;
        return !(skip_footprint && x >= rear && x <= front && std::abs(y) <= half_width);
    };
    auto key_of = [&](std::size_t i, double x, double y) -> std::int32_t {
        if (columns != nullptr) return columns->At(i);
        if (single_column) return 0;
        const auto dx = static_cast<float>(x - sensor.x);
        const auto dy = static_cast<float>(y - sensor.y);
        const double a = (FastAtan2(dy, dx) + kPi) * bin_scale;
        return std::min(azimuth_bins_ - 1, std::max(0, static_cast<std::int32_t>(a)));
    };
    auto gathered = [&](std::size_t i, double x, double y, double z, std::int32_t key) {
        return Gathered{static_cast<float>(x - sensor.x), static_cast<float>(y - sensor.y),
                        static_cast<float>(z), static_cast<std::int32_t>(i), key};
    };
    if (single_column) {
        gathered_.reserve(n);
        VisitPoints(points, [&](std::size_t i, double x, double y, double z) {
            if (usable(x, y, z)) gathered_.push_back(gathered(i, x, y, z, 0));
        });
        return;
    }
    // Pass 1: the usable points with their keys, in input order, and the key range. The one
    // pass over the input: the grouping below reads only the (fewer) usable points. Azimuth
    // bins span [0, bins) and are counted on the way.
    if (staged_.size() < n) staged_.resize(n);  // only grows: no clearing per call
    const bool binned = columns == nullptr && azimuth_bins_ <= (1 << 16);
    if (binned) count_.assign(static_cast<std::size_t>(azimuth_bins_) + 1, 0);
    std::size_t kept = 0;
    std::int32_t lo = std::numeric_limits<std::int32_t>::max();
    std::int32_t hi = std::numeric_limits<std::int32_t>::min();
    VisitPoints(points, [&](std::size_t i, double x, double y, double z) {
        if (!usable(x, y, z)) return;
        const std::int32_t key = key_of(i, x, y);
        staged_[kept++] = gathered(i, x, y, z, key);
        if (binned) {
            ++count_[static_cast<std::size_t>(key) + 1];
        } else {
            lo = std::min(lo, key);
            hi = std::max(hi, key);
        }
    });
    if (binned) {
        lo = 0;
        hi = azimuth_bins_ - 1;
    }
    const Gathered* const staged = staged_.data();
    group_begin_.clear();
    grouped_.resize(kept);
    if (kept == 0) {
        group_begin_.push_back(0);
        return;
    }
    // Pass 2: a counting sort by key into grouped_ (stable: input order inside a group), or,
    // for sparse keys over a wide range, a stable sort.
    const auto range = static_cast<std::size_t>(static_cast<std::int64_t>(hi) - lo + 1);
    if (binned || range <= std::max<std::size_t>(4 * kept, 1U << 16U)) {
        if (!binned) {
            count_.assign(range + 1, 0);
            for (std::size_t k = 0; k < kept; ++k) {
                ++count_[static_cast<std::size_t>(staged[k].key - lo) + 1];
            }
        }
        for (std::size_t k = 1; k <= range; ++k) count_[k] += count_[k - 1];
        for (std::size_t k = 0; k < range; ++k) {
            if (count_[k + 1] > count_[k]) group_begin_.push_back(count_[k]);
        }
        for (std::size_t k = 0; k < kept; ++k) {
            grouped_[count_[static_cast<std::size_t>(staged[k].key - lo)]++] = staged[k];
        }
    } else {
        std::copy(staged, staged + kept, grouped_.begin());
        std::stable_sort(grouped_.begin(), grouped_.end(),
                         [](const Gathered& a, const Gathered& b) { return a.key < b.key; });
        for (std::size_t k = 0; k < grouped_.size(); ++k) {
            if (k == 0 || grouped_[k].key != grouped_[k - 1].key) group_begin_.push_back(k);
        }
    }
    group_begin_.push_back(grouped_.size());
}

// Sec. V-A for one column: project, sort once by s, find the surface, classify.
void ScanAnalyzer::AnalyzeColumn(const Gathered* begin, const Gathered* end, const Vec3& sensor,
                                 DirectionFrom how, ScanResult* out) {
    const auto n = static_cast<std::size_t>(end - begin);
    const std::int32_t key = begin->key;
    // 1. The column's direction: the bin centre, or the points' principal direction.
    double dir_x = 1.0;
    double dir_y = 0.0;
    if (how == DirectionFrom::kBinCentre) {
        const double a = -kPi + (key + 0.5) * (2.0 * kPi / azimuth_bins_);
        dir_x = std::cos(a);
        dir_y = std::sin(a);
    } else {
        dx_.resize(n);
        dy_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            dx_[i] = begin[i].dx;
            dy_[i] = begin[i].dy;
        }
        PrincipalDirection(dx_.data(), dy_.data(), n, &dir_x, &dir_y);
    }
    const ColumnFrame frame =
        MakeColumnFrame(sensor.x, sensor.y, sensor.z, dir_x, dir_y, config_.vehicle);
    // 2. In-plane coordinates, sorted ascending by s (ties by z, then input order: the position
    //    in the column, which Gather keeps in input order).
    //    With them the elevations in arrival order, for the beam spacing: a ring scanner
    //    delivers a column beam by beam, nearly ordered by elevation, so sorting them costs a
    //    pass (the s order of a cluttered column is far from it). The same arithmetic as
    //    ColumnData::ResetPerPoint.
    sorted_.resize(n);
    arrival_elevation_.resize(n);
    const auto sensor_z = static_cast<float>(sensor.z);
    for (std::size_t i = 0; i < n; ++i) {
        const float s = static_cast<float>(begin[i].dx * frame.dir_x + begin[i].dy * frame.dir_y);
        sorted_[i] = {{s, begin[i].z}, static_cast<std::int32_t>(i)};
        arrival_elevation_[i] = FastAtan2(sorted_[i].p.z - sensor_z, s);
    }
    QuantisedSortBy(
        &sorted_, &sort_scratch_, [](const Sorted& a) { return a.p.s; },
        [](const Sorted& a, const Sorted& b) {
            if (a.p.s != b.p.s) return a.p.s < b.p.s;
            if (a.p.z != b.p.z) return a.p.z < b.p.z;
            return a.index < b.index;
        });
    ColumnData& col = col_;
    col.sensor_z = sensor_z;
    col.p.resize(n);
    col.elevation.resize(n);                              // in place, for ResetPerPoint
    float top = -std::numeric_limits<float>::infinity();  // taken here, which spares a pass
    for (std::size_t i = 0; i < n; ++i) {
        col.p[i] = sorted_[i].p;
        const float e = arrival_elevation_[static_cast<std::size_t>(sorted_[i].index)];
        col.elevation[i] = e;
        top = std::max(top, e);
    }
    col.ResetPerPoint(col.elevation.data(), top);
    col.arrival.resize(n);  // for the stages that sort points by elevation
    for (std::size_t i = 0; i < n; ++i) {
        col.arrival[static_cast<std::size_t>(sorted_[i].index)] = static_cast<std::uint32_t>(i);
    }
    col.ring_frame = ring_frame_;
    col.beam_elevation.clear();
    col.beam_gap.clear();
    col.beam_spacing = params_.beam_spacing > 0.0F ? params_.beam_spacing
                                                   : EstimateBeamSpacing(&col, kDefaultBeamSpacing,
                                                                         arrival_elevation_.data());
    // 3. Ground representatives (Eq. 1-2) from gr_0 beneath the front of the footprint, on the
    //    plane the footprint stands on.
    const double gr0_x = frame.foot_x + frame.gr0_s * frame.dir_x;
    const double gr0_y = frame.foot_y + frame.gr0_s * frame.dir_y;
    //    The plane comes from the wheels' contacts, and a wheel on a rock or over a step's
    //    edge tilts it as much as a slope does: trusted within the ground band.
    const float band = params_.bands.ground_band;
    const PlanePoint gr0{
        static_cast<float>(frame.gr0_s),
        std::clamp(static_cast<float>(plane_x_ * gr0_x + plane_y_ * gr0_y), -band, band)};
    reps_.clear();
    RepresentativeSearch search = params_.search;
    search.gap_above = sensor.z;  // the gap rule judges points hit by rising beams
    ExtractRepresentatives(col.p.data(), n, gr0, search, &reps_, &rep_scratch_);
    // (Beyond the paper: no representative may float over a beam that passed beneath it.)
    DropFloatingRepresentatives(col.p.data(), n, col.sensor_z, params_.floating_margin, &reps_);
    col.profile.Reset(gr0);
    col.profile.AppendAll(col.p.data(), reps_);
    // 4. The five classes by height over the surface (Fig. 3), after the refinements of the
    //    surface (lower repair, objects on the ground) and the step faces (V-C).
    col.Classify(params_.bands);
    RefineSurface(&col, params_);
    // 5. Vegetation by shadow and penetration (V-B), negative obstacles and roughness (V-C).
    AnalyzeShadows(&col, params_);
    MarkSteps(&col, params_);
    ComputeRoughness(&col, params_, key);
    FindNegativeObstacles(&col, params_);
    // 6. Clusters with the compatibility rules (V-D), and the rating.
    const int clusters = ClusterAndJudge(&col, params_);
    RatePoints(&col, params_, clusters);
    // 7. Back to input order; the slope angle is computed once per run of equal slopes (one
    //    profile segment).
    //    (Every array through a pointer read once: to the compiler, each byte stored could
    //    change the vectors themselves.)
    std::uint8_t* const label = out->label.data();
    float* const ground_distance = out->ground_distance.data();
    std::int32_t* const column = out->column.data();
    std::uint8_t* const obstacle = out->obstacle.data();
    std::uint8_t* const critical = out->critical.data();
    float* const rating = out->rating.data();
    std::int32_t* const cluster = out->cluster.data();
    float* const local_slope = out->local_slope.data();
    float* const local_roughness = out->local_roughness.data();
    const Sorted* const order = sorted_.data();
    const PointClass* const cls = col.cls.data();
    const Obstacle* const verdict = col.obstacle.data();
    const std::int32_t* const id = col.cluster.data();
    const float* const height = col.height.data();
    const float* const severity = col.rating.data();
    const float* const slope = col.slope.data();
    const float* const roughness = col.roughness.data();
    const std::int32_t first_id = next_cluster_;
    float angle_of = 0.0F;  // the slope `angle` belongs to
    float angle = 0.0F;
    for (std::size_t i = 0; i < n; ++i) {
        const auto idx = static_cast<std::size_t>(begin[order[i].index].index);
        label[idx] = static_cast<std::uint8_t>(cls[i]);
        ground_distance[idx] = height[i];
        column[idx] = key;
        obstacle[idx] = static_cast<std::uint8_t>(verdict[i]);
        critical[idx] = IsCritical(verdict[i]) ? 1 : 0;
        rating[idx] = severity[i];
        cluster[idx] = id[i] >= 0 ? id[i] + first_id : -1;
        if (cls[i] == PointClass::kGround) {
            if (slope[i] != angle_of) {
                angle_of = slope[i];
                angle = FastAtan2(angle_of, 1.0F);
            }
            local_slope[idx] = angle;
            local_roughness[idx] = roughness[i];
        }
    }
    next_cluster_ += clusters;
    const auto& nodes = col.profile.Nodes();
    const auto& node_points = col.profile.NodePoints();
    const std::size_t at = out->ground_index.size();
    out->ground.insert(out->ground.end(), nodes.begin(), nodes.end());
    out->ground_column.insert(out->ground_column.end(), nodes.size(), key);
    out->ground_index.resize(at + nodes.size());
    for (std::size_t k = 0; k < nodes.size(); ++k) {
        const std::int32_t pt = node_points[k];
        out->ground_index[at + k] =
            pt < 0 ? -1 : begin[sorted_[static_cast<std::size_t>(pt)].index].index;
    }
    out->roughness.insert(out->roughness.end(), col.windows.begin(), col.windows.end());
}

}  // namespace undergrowth::scan
