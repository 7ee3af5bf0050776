// nanobind bindings of the C++ core: module `undergrowth._core`.
//
// Conversions live only here. Arrays come in as strided views (no copy) and go out as numpy
// arrays that own the vectors the core filled. The Python package (python/undergrowth) wraps
// these functions with argument checking and the public names of DESIGN.md.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "undergrowth/core/config.hpp"
#include "undergrowth/core/types.hpp"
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
        .def("analyze_scan", &AnalyzeScan<float>, "points"_a, "sensor"_a)
        .def("analyze_scan", &AnalyzeScan<double>, "points"_a, "sensor"_a)
        .def("analyze_cloud", &AnalyzeCloud<float>, "points"_a, "sensor"_a, "column"_a = nb::none())
        .def("analyze_cloud", &AnalyzeCloud<double>, "points"_a, "sensor"_a,
             "column"_a = nb::none());
}
