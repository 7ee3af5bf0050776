// nanobind bindings of the C++ core: module `undergrowth._core`.
//
// Conversions live only here. Arrays come in as strided views (no copy) and go out as numpy
// arrays that own the vectors the core filled. The Python package (python/undergrowth) wraps
// these functions with argument checking and the public names of DESIGN.md.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "undergrowth/core/config.hpp"
#include "undergrowth/core/types.hpp"
#include "undergrowth/memory/layers.hpp"
#include "undergrowth/pipeline/pipeline.hpp"
#include "undergrowth/plan/wavefront.hpp"
#include "undergrowth/scan/scan_analyzer.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace ug = undergrowth;

namespace {

// ---- arrays ----------------------------------------------------------------------------------

template <class T>
nb::ndarray<nb::numpy, T> ToNumpy(std::vector<T>&& v, std::initializer_list<size_t> shape) {
    auto* heap = new std::vector<T>(std::move(v));
    nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
    return nb::ndarray<nb::numpy, T>(heap->data(), shape, owner);
}

nb::ndarray<nb::numpy, bool> ToNumpyBool(std::vector<std::uint8_t>&& v) {
    static_assert(sizeof(bool) == sizeof(std::uint8_t));
    auto* heap = new std::vector<std::uint8_t>(std::move(v));
    nb::capsule owner(heap,
                      [](void* p) noexcept { delete static_cast<std::vector<std::uint8_t>*>(p); });
    return nb::ndarray<nb::numpy, bool>(reinterpret_cast<bool*>(heap->data()), {heap->size()},
                                        owner);
}

template <class T>
ug::PointsView ViewOf(const nb::ndarray<const T, nb::ndim<2>, nb::device::cpu>& a) {
    if (a.shape(1) != 3) {
        throw std::invalid_argument("points: expected shape (N, 3), got (" +
                                    std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) +
                                    ")");
    }
    ug::PointsView v;
    if constexpr (std::is_same_v<T, float>)
        v.f32 = a.data();
    else
        v.f64 = a.data();
    v.n = a.shape(0);
    v.row_stride = a.stride(0);
    v.col_stride = a.stride(1);
    return v;
}

ug::Vec3 SensorOf(const nb::ndarray<const double, nb::shape<3>, nb::device::cpu>& s) {
    return {s(0), s(1), s(2)};
}

using ColumnArray = nb::ndarray<const std::int32_t, nb::ndim<1>, nb::device::cpu>;

nb::dict ResultToDict(ug::scan::ScanResult&& r) {
    const size_t n = r.size();
    const size_t k = r.ground.size();
    std::vector<float> ground(2 * k);
    for (size_t i = 0; i < k; ++i) {
        ground[2 * i] = r.ground[i].s;
        ground[2 * i + 1] = r.ground[i].z;
    }
    const size_t w = r.roughness.size();
    std::vector<float> rough(4 * w);
    std::vector<std::int32_t> rough_column(w);
    for (size_t i = 0; i < w; ++i) {
        const auto& x = r.roughness[i];
        rough[4 * i] = x.s_begin;
        rough[4 * i + 1] = x.s_end;
        rough[4 * i + 2] = x.slope;
        rough[4 * i + 3] = x.variance;
        rough_column[i] = x.column;
    }
    nb::dict d;
    d["label"] = ToNumpy(std::move(r.label), {n});
    d["obstacle"] = ToNumpy(std::move(r.obstacle), {n});
    d["critical"] = ToNumpyBool(std::move(r.critical));
    d["rating"] = ToNumpy(std::move(r.rating), {n});
    d["cluster"] = ToNumpy(std::move(r.cluster), {n});
    d["ground_distance"] = ToNumpy(std::move(r.ground_distance), {n});
    d["column"] = ToNumpy(std::move(r.column), {n});
    d["ground"] = ToNumpy(std::move(ground), {k, 2});
    d["ground_column"] = ToNumpy(std::move(r.ground_column), {k});
    d["ground_index"] = ToNumpy(std::move(r.ground_index), {k});
    d["roughness"] = ToNumpy(std::move(rough), {w, 4});
    d["roughness_column"] = ToNumpy(std::move(rough_column), {w});
    d["local_slope"] = ToNumpy(std::move(r.local_slope), {n});
    d["local_roughness"] = ToNumpy(std::move(r.local_roughness), {n});
    return d;
}

// ---- config ----------------------------------------------------------------------------------

template <class T>
const char* TypeName() {
    if constexpr (std::is_same_v<T, bool>)
        return "bool";
    else if constexpr (std::is_integral_v<T>)
        return "int";
    else
        return "float";
}

// Calls f(value&, FieldInfo) for the field section.key; false if there is none.
template <class C, class F>
bool WithField(C& config, const std::string& section, const std::string& key, F&& f) {
    bool found = false;
    C::Sections(config, [&](const char* name, auto& sec) {
        if (found || section != name) return;
        using S = std::decay_t<decltype(sec)>;
        S::Fields(sec, [&](auto& value, const ug::FieldInfo& info) {
            if (!found && key == info.key) {
                f(value, info);
                found = true;
            }
        });
    });
    return found;
}

std::string Dotted(const std::string& section, const std::string& key) {
    return section + "." + key;
}

nb::list Schema() {
    nb::list out;
    const ug::Config defaults;
    ug::Config::Sections(defaults, [&out](const char* name, const auto& sec) {
        using S = std::decay_t<decltype(sec)>;
        S::Fields(sec, [&](const auto& value, const ug::FieldInfo& f) {
            using T = std::decay_t<decltype(value)>;
            nb::dict d;
            d["section"] = name;
            d["key"] = f.key;
            d["type"] = TypeName<T>();
            d["default"] = value;
            d["lo"] = f.lo;
            d["hi"] = f.hi;
            d["lo_open"] = f.lo_open;
            d["hi_open"] = f.hi_open;
            d["unit"] = f.unit;
            d["doc"] = f.doc;
            out.append(d);
        });
    });
    return out;
}

nb::object GetField(const ug::Config& c, const std::string& section, const std::string& key) {
    nb::object out;
    if (!WithField(c, section, key,
                   [&out](const auto& v, const ug::FieldInfo&) { out = nb::cast(v); })) {
        throw std::invalid_argument(Dotted(section, key) + ": unknown configuration key");
    }
    return out;
}

void SetField(ug::Config& c, const std::string& section, const std::string& key, nb::handle value) {
    const bool found = WithField(c, section, key, [&](auto& v, const ug::FieldInfo&) {
        using T = std::decay_t<decltype(v)>;
        const bool is_bool = PyBool_Check(value.ptr()) != 0;
        if constexpr (std::is_same_v<T, bool>) {
            if (!is_bool) throw std::invalid_argument(Dotted(section, key) + ": expected a bool");
            v = nb::cast<bool>(value);
        } else if constexpr (std::is_integral_v<T>) {
            if (is_bool || !PyLong_Check(value.ptr())) {
                throw std::invalid_argument(Dotted(section, key) + ": expected an int");
            }
            v = nb::cast<T>(value);
        } else {
            if (is_bool || !(PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr()))) {
                throw std::invalid_argument(Dotted(section, key) + ": expected a number");
            }
            v = PyFloat_AsDouble(value.ptr());
        }
    });
    if (!found) throw std::invalid_argument(Dotted(section, key) + ": unknown configuration key");
}

// ---- analyzer --------------------------------------------------------------------------------

template <class T>
nb::dict AnalyzeScan(ug::scan::ScanAnalyzer& a,
                     const nb::ndarray<const T, nb::ndim<2>, nb::device::cpu>& points,
                     const nb::ndarray<const double, nb::shape<3>, nb::device::cpu>& sensor) {
    const ug::PointsView view = ViewOf(points);
    const ug::Vec3 origin = SensorOf(sensor);
    ug::scan::ScanResult r;
    {
        nb::gil_scoped_release release;
        a.AnalyzeScan(view, origin, &r);
    }
    return ResultToDict(std::move(r));
}

template <class T>
nb::dict AnalyzeCloud(ug::scan::ScanAnalyzer& a,
                      const nb::ndarray<const T, nb::ndim<2>, nb::device::cpu>& points,
                      const nb::ndarray<const double, nb::shape<3>, nb::device::cpu>& sensor,
                      std::optional<ColumnArray> column) {
    const ug::PointsView view = ViewOf(points);
    const ug::Vec3 origin = SensorOf(sensor);
    ug::ColumnsView cols;
    if (column) cols = {column->data(), column->shape(0), column->stride(0)};
    ug::scan::ScanResult r;
    {
        nb::gil_scoped_release release;
        a.AnalyzeCloud(view, origin, column ? &cols : nullptr, &r);
    }
    return ResultToDict(std::move(r));
}

// ---- pipeline, map, sensors -----------------------------------------------------------------

using Matrix = nb::ndarray<const double, nb::shape<4, 4>, nb::device::cpu>;

std::array<double, 16> RowMajor(const Matrix& m) {
    std::array<double, 16> out{};
    for (size_t i = 0; i < 4; ++i) {
        for (size_t j = 0; j < 4; ++j) out[4 * i + j] = m(i, j);
    }
    return out;
}

template <class T>
nb::dict Process(ug::Pipeline& p, const nb::ndarray<const T, nb::ndim<2>, nb::device::cpu>& points,
                 const Matrix& pose, std::optional<ColumnArray> column,
                 std::optional<Matrix> sensor_pose, double stamp) {
    const ug::PointsView view = ViewOf(points);
    const std::array<double, 16> world_T_vehicle = RowMajor(pose);
    std::array<double, 16> vehicle_T_sensor{};
    if (sensor_pose) vehicle_T_sensor = RowMajor(*sensor_pose);
    ug::ColumnsView cols;
    if (column) cols = {column->data(), column->shape(0), column->stride(0)};
    ug::scan::ScanResult r;
    ug::StageTiming timing;
    {
        nb::gil_scoped_release release;
        p.Process(view, world_T_vehicle.data(), column ? &cols : nullptr,
                  sensor_pose ? vehicle_T_sensor.data() : nullptr, stamp, &r, &timing);
    }
    nb::dict d = ResultToDict(std::move(r));
    nb::dict t;
    t["transform"] = timing.transform;
    t["analysis"] = timing.analysis;
    t["map"] = timing.map;
    t["sensors"] = timing.sensors;
    t["total"] = timing.total;
    d["timing"] = t;
    return d;
}

nb::dict MapInfo(const ug::memory::GridMap& m) {
    nb::dict d;
    d["size"] = m.Size();
    d["resolution"] = m.Resolution();
    d["element_fields"] = m.ElementFields();
    d["origin"] = nb::make_tuple(m.Origin().x, m.Origin().y);
    d["placed"] = m.Placed();
    d["voxels"] = m.Voxels();
    d["voxel_size"] = m.VoxelSize();
    d["bytes"] = m.Bytes();
    return d;
}

nb::ndarray<nb::numpy, float> MapLayer(const ug::memory::GridMap& m, const std::string& name) {
    const auto n = static_cast<size_t>(m.Size());
    std::vector<float> out(n * n);
    ug::memory::Layer(m, name, out.data());
    return ToNumpy(std::move(out), {n, n});
}

nb::ndarray<nb::numpy, std::int8_t> MapOccupancy(const ug::memory::GridMap& m) {
    const auto n = static_cast<size_t>(m.Size());
    std::vector<std::int8_t> out(n * n);
    ug::memory::Occupancy(m, out.data());
    return ToNumpy(std::move(out), {n, n});
}

nb::object MapQuery(const ug::memory::GridMap& m, double x, double y) {
    ug::memory::Index idx;
    if (!m.IndexOf(x, y, &idx)) return nb::none();
    const ug::memory::Field& f = m.At(idx);
    const ug::memory::FieldSummary s = m.Summary(idx);
    nb::dict d;
    d["row"] = idx.row;
    d["col"] = idx.col;
    d["known"] = s.known;
    d["elevation"] = f.ground.elevation;
    d["slope"] = f.ground.slope;
    d["roughness"] = f.ground.roughness;
    d["obstacle"] = static_cast<ug::Obstacle>(s.type);
    d["rating"] = s.rating;
    d["vegetation"] = s.vegetation;
    d["permeability"] = s.permeability;
    d["top"] = s.top;
    d["object"] = s.object;
    nb::list parts;
    const char* slots[] = {"vegetation", "solid", "negative", "overhang"};
    for (int k = 0; k < ug::memory::kSlots; ++k) {
        const ug::memory::ObjectPart& p = f.parts[static_cast<size_t>(k)];
        if (p.Empty()) continue;
        nb::dict pd;
        pd["slot"] = slots[k];
        pd["type"] = p.type;
        pd["bottom"] = m.Bottom(f, p);
        pd["top"] = m.Top(f, p);
        pd["object"] = m.Root(p.object);
        pd["hits"] = p.hits;
        pd["critical_hits"] = p.critical;  // of hits, returns judged critical by their scans
        pd["marked"] = p.marked;           // found by the bumper (mark_critical)
        pd["stamp"] = p.stamp;
        parts.append(pd);
    }
    d["parts"] = parts;
    std::vector<std::uint16_t> hits(static_cast<size_t>(m.Voxels()));
    std::vector<std::uint16_t> passes(static_cast<size_t>(m.Voxels()));
    for (int k = 0; k < m.Voxels(); ++k) {
        hits[static_cast<size_t>(k)] = m.VoxelHits(idx, k);
        passes[static_cast<size_t>(k)] = m.VoxelPasses(idx, k);
    }
    const size_t v = hits.size();
    d["voxel_hits"] = ToNumpy(std::move(hits), {v});
    d["voxel_passes"] = ToNumpy(std::move(passes), {v});
    return d;
}

using F32 = nb::ndarray<const float, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using U8 = nb::ndarray<const std::uint8_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using I32 = nb::ndarray<const std::int32_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

void MapInsert(ug::memory::GridMap& m,
               const nb::ndarray<const float, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>& xyz,
               const U8& label, const U8& obstacle, const I32& cluster, const F32& height,
               const F32& slope, const F32& roughness, std::array<double, 3> sensor, double stamp) {
    const size_t n = xyz.shape(0);
    for (size_t len : {label.shape(0), obstacle.shape(0), cluster.shape(0), height.shape(0),
                       slope.shape(0), roughness.shape(0)}) {
        if (len != n) throw std::invalid_argument("insert: every array needs one value per point");
    }
    ug::memory::MapFrame f;
    f.xyz = xyz.data();
    f.n = n;
    f.label = label.data();
    f.obstacle = obstacle.data();
    f.cluster = cluster.data();
    f.height = height.data();
    f.slope = slope.data();
    f.roughness = roughness.data();
    f.sensor = {sensor[0], sensor[1], sensor[2]};
    f.stamp = stamp;
    m.Insert(f);
}

nb::dict SectorToDict(const ug::sensors::SectorMap& s) {
    nb::dict d;
    d["name"] = s.name;
    d["kind"] = s.kind == ug::sensors::SectorKind::kPolar ? "polar" : "cartesian";
    d["critical"] = s.critical_only;
    d["distance"] = ToNumpy(std::vector<float>(s.distance), {s.distance.size()});
    d["rating"] = ToNumpy(std::vector<float>(s.rating), {s.rating.size()});
    d["type"] = ToNumpy(std::vector<std::uint8_t>(s.type), {s.type.size()});
    d["count"] = ToNumpy(std::vector<std::int32_t>(s.count), {s.count.size()});
    d["angle"] = ToNumpy(std::vector<float>(s.angle), {s.angle.size()});
    std::vector<float> centres;
    for (size_t k = 0; k < s.centre_x.size(); ++k) {
        centres.push_back(s.centre_x[k]);
        centres.push_back(s.centre_y[k]);
    }
    d["centres"] = ToNumpy(std::move(centres), {s.centre_x.size(), 2});
    return d;
}

nb::dict RegionToDict(const ug::sensors::SectorRegion& r) {
    nb::dict d;
    d["name"] = r.name;
    d["kind"] = r.kind == ug::sensors::SectorKind::kPolar ? "polar" : "cartesian";
    d["origin_x"] = r.origin_x;
    d["origin_y"] = r.origin_y;
    d["heading"] = r.heading;
    d["fov"] = r.fov;
    d["sector_width"] = r.sector_width;
    d["range"] = r.range;
    d["x0"] = r.x0, d["x1"] = r.x1, d["y0"] = r.y0, d["y1"] = r.y1;
    d["nx"] = r.nx, d["ny"] = r.ny;
    return d;
}

ug::sensors::SectorRegion RegionFromDict(const nb::dict& d) {
    ug::sensors::SectorRegion r;
    r.name = nb::cast<std::string>(d["name"]);
    const std::string kind = nb::cast<std::string>(d["kind"]);
    if (kind != "polar" && kind != "cartesian") {
        throw std::invalid_argument("regions: kind must be 'polar' or 'cartesian', got '" + kind +
                                    "'");
    }
    r.kind =
        kind == "polar" ? ug::sensors::SectorKind::kPolar : ug::sensors::SectorKind::kCartesian;
    auto get = [&d](const char* key, double fallback) {
        return d.contains(key) ? nb::cast<double>(d[key]) : fallback;
    };
    r.origin_x = get("origin_x", r.origin_x);
    r.origin_y = get("origin_y", r.origin_y);
    r.heading = get("heading", r.heading);
    r.fov = get("fov", r.fov);
    r.sector_width = get("sector_width", r.sector_width);
    r.range = get("range", r.range);
    r.x0 = get("x0", r.x0), r.x1 = get("x1", r.x1), r.y0 = get("y0", r.y0), r.y1 = get("y1", r.y1);
    auto get_int = [&](const char* key, int fallback) {
        const double v = get(key, fallback);
        if (!(std::abs(v) <= 1e9) || v != std::floor(v)) {
            throw std::invalid_argument("regions: '" + r.name + "' " + key +
                                        " must be a whole number");
        }
        return static_cast<int>(v);
    };
    r.nx = get_int("nx", r.nx);
    r.ny = get_int("ny", r.ny);
    return r;
}

// ---- planning --------------------------------------------------------------------------------

using Grid2 = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

nb::ndarray<nb::numpy, double> RelaxWavefront(const Grid2& d, const Grid2& cost, double limit) {
    if (d.shape(0) != cost.shape(0) || d.shape(1) != cost.shape(1)) {
        throw std::invalid_argument("cost: expected the shape of d (" + std::to_string(d.shape(0)) +
                                    ", " + std::to_string(d.shape(1)) + "), got (" +
                                    std::to_string(cost.shape(0)) + ", " +
                                    std::to_string(cost.shape(1)) + ")");
    }
    const std::size_t rows = d.shape(0);
    const std::size_t cols = d.shape(1);
    std::vector<double> out(d.data(), d.data() + rows * cols);
    std::string error;
    {
        nb::gil_scoped_release release;
        error = ug::plan::RelaxWavefront(out.data(), cost.data(), rows, cols, limit);
    }
    if (!error.empty()) throw std::invalid_argument(error);
    return ToNumpy(std::move(out), {rows, cols});
}

}  // namespace

NB_MODULE(_core, m) {
    m.doc() = "undergrowth C++ core (bindings; use the `undergrowth` package, not this module)";
    m.attr("__version__") = UNDERGROWTH_VERSION;

    nb::enum_<ug::PointClass>(m, "PointClass", nb::is_arithmetic(),
                              "Class of a point relative to the load-bearing surface")
        .value("UNKNOWN", ug::PointClass::kUnknown)
        .value("GROUND", ug::PointClass::kGround)
        .value("BENEATH_GROUND", ug::PointClass::kBeneathGround)
        .value("NEAR_GROUND", ug::PointClass::kNearGround)
        .value("FAR_GROUND", ug::PointClass::kFarGround)
        .value("SKY", ug::PointClass::kSky);

    nb::enum_<ug::Obstacle>(m, "Obstacle", nb::is_arithmetic(), "Obstacle verdict of a point")
        .value("NONE", ug::Obstacle::kNone)
        .value("VEGETATION", ug::Obstacle::kVegetation)
        .value("TACTILE", ug::Obstacle::kTactile)
        .value("INSURMOUNTABLE", ug::Obstacle::kInsurmountable)
        .value("OVERHANGING", ug::Obstacle::kOverhanging)
        .value("HARMLESS_OVERHANG", ug::Obstacle::kHarmlessOverhang)
        .value("NEGATIVE", ug::Obstacle::kNegative)
        .value("STEP", ug::Obstacle::kStep);

    m.def("relax_wavefront", &RelaxWavefront, "d"_a, "cost"_a, "limit"_a = HUGE_VAL,
          "Cost to come over an 8-connected grid from the cells with finite d (Dijkstra): "
          "d[u] = min(d[u], d[v] + step * cost[u]), step 1 or sqrt(2); a new array. With a "
          "finite limit it stops there: exact below limit, at least limit elsewhere");

    nb::class_<ug::Config>(m, "CoreConfig", "The C++ configuration (all sections)")
        .def(nb::init<>())
        .def("get", &GetField, "section"_a, "key"_a)
        .def("set", &SetField, "section"_a, "key"_a, "value"_a)
        .def("validate", [](const ug::Config& c) { return ug::Validate(c); })
        .def_static("schema", &Schema,
                    "Every field: section, key, type, default, bounds, unit and meaning");

    nb::class_<ug::scan::ScanAnalyzer>(m, "CoreScanAnalyzer")
        .def(nb::init<const ug::Config&>(), "config"_a)
        .def_prop_ro("azimuth_bins", &ug::scan::ScanAnalyzer::AzimuthBins)
        .def("set_footprint_plane", &ug::scan::ScanAnalyzer::SetFootprintPlane, "slope_x"_a,
             "slope_y"_a)
        .def("analyze_scan", &AnalyzeScan<float>, "points"_a, "sensor"_a)
        .def("analyze_scan", &AnalyzeScan<double>, "points"_a, "sensor"_a)
        .def("analyze_cloud", &AnalyzeCloud<float>, "points"_a, "sensor"_a, "column"_a = nb::none())
        .def("analyze_cloud", &AnalyzeCloud<double>, "points"_a, "sensor"_a,
             "column"_a = nb::none());

    nb::class_<ug::memory::GridMap>(m, "CoreGridMap")
        .def(nb::init<const ug::Config&>(), "config"_a)
        .def("info", &MapInfo)
        .def("layer", &MapLayer, "name"_a)
        .def_static("layer_names", []() { return ug::memory::LayerNames(); })
        .def("occupancy", &MapOccupancy)
        .def("query", &MapQuery, "x"_a, "y"_a)
        .def("recentre", &ug::memory::GridMap::Recentre, "x"_a, "y"_a)
        .def("clear", &ug::memory::GridMap::Clear)
        .def("mark_critical", &ug::memory::GridMap::MarkCritical, "x"_a, "y"_a, "radius"_a,
             "stamp"_a = 0.0)
        .def("insert", &MapInsert, "xyz"_a, "label"_a, "obstacle"_a, "cluster"_a, "height"_a,
             "slope"_a, "roughness"_a, "sensor"_a, "stamp"_a);

    nb::class_<ug::Pipeline>(m, "CorePipeline")
        .def(nb::init<const ug::Config&>(), "config"_a)
        .def("process", &Process<float>, "points"_a, "pose"_a, "column"_a = nb::none(),
             "sensor_pose"_a = nb::none(), "stamp"_a = 0.0)
        .def("process", &Process<double>, "points"_a, "pose"_a, "column"_a = nb::none(),
             "sensor_pose"_a = nb::none(), "stamp"_a = 0.0)
        .def_prop_ro(
            "map", [](ug::Pipeline& p) -> ug::memory::GridMap& { return p.MutableMap(); },
            nb::rv_policy::reference_internal)
        .def("sensors",
             [](const ug::Pipeline& p) {
                 nb::list out;
                 for (const auto& s : p.Sensors()) out.append(SectorToDict(s));
                 return out;
             })
        .def("regions",
             [](const ug::Pipeline& p) {
                 nb::list out;
                 for (const auto& r : p.Regions()) out.append(RegionToDict(r));
                 return out;
             })
        .def("set_regions",
             [](ug::Pipeline& p, const nb::list& regions) {
                 std::vector<ug::sensors::SectorRegion> rs;
                 for (nb::handle h : regions) rs.push_back(RegionFromDict(nb::cast<nb::dict>(h)));
                 p.SetRegions(std::move(rs));
             })
        .def("world_points", [](const ug::Pipeline& p) {
            std::vector<float> w = p.WorldPoints();
            const size_t n = w.size() / 3;
            return ToNumpy(std::move(w), {n, 3});
        });
}
