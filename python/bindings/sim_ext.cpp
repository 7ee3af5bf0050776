// nanobind bindings of the simulator: module `undergrowth._sim`.
//
// Conversions live only here. The Python package undergrowth.sim builds worlds from scenario
// files and passes them in as flat arrays; scans come back as numpy arrays that own the
// vectors the caster filled.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/random.hpp"
#include "sim/scanner.hpp"
#include "sim/sensor_model.hpp"
#include "sim/truth_map.hpp"
#include "sim/world.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace sim = undergrowth::sim;

namespace {

template <class T>
using In1 = nb::ndarray<const T, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
template <class T>
using In2 = nb::ndarray<const T, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

template <class T>
nb::ndarray<nb::numpy, T> ToNumpy(std::vector<T>&& v, std::initializer_list<size_t> shape) {
    auto* heap = new std::vector<T>(std::move(v));
    nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
    return nb::ndarray<nb::numpy, T>(heap->data(), shape, owner);
}

template <class T, class A>
std::vector<T> Copy(const A& a) {
    return std::vector<T>(a.data(), a.data() + a.size());
}

void Expect(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
}

sim::TerrainData Terrain(double x0, double y0, double res, const In2<float>& height,
                         const In2<std::uint8_t>& truth, const In2<float>& veg_height,
                         const In2<float>& veg_density, const In2<std::uint8_t>& veg_material) {
    sim::TerrainData d;
    d.x0 = x0;
    d.y0 = y0;
    d.resolution = res;
    d.ny = static_cast<int>(height.shape(0));
    d.nx = static_cast<int>(height.shape(1));
    d.height = Copy<float>(height);
    d.truth = Copy<std::uint8_t>(truth);
    d.veg_height = Copy<float>(veg_height);
    d.veg_density = Copy<float>(veg_density);
    d.veg_material = Copy<std::uint8_t>(veg_material);
    return d;
}

std::vector<sim::Primitive> Shapes(const In1<std::uint8_t>& shape, const In2<double>& a,
                                   const In2<double>& b, const In1<double>& radius,
                                   const In1<double>& yaw) {
    const size_t n = shape.shape(0);
    Expect(a.shape(0) == n && b.shape(0) == n && radius.shape(0) == n && yaw.shape(0) == n &&
               a.shape(1) == 3 && b.shape(1) == 3,
           "objects: a and b must be (K, 3), radius and yaw (K,)");
    std::vector<sim::Primitive> out;
    out.reserve(n);
    for (size_t k = 0; k < n; ++k) {
        const sim::Vec3 pa{a(k, 0), a(k, 1), a(k, 2)};
        const sim::Vec3 pb{b(k, 0), b(k, 1), b(k, 2)};
        switch (shape(k)) {
            case 0:
                out.push_back(sim::MakeDisk(pa, pb.x, pb.y, yaw(k)));
                break;
            case 1:
                out.push_back(sim::MakeBox(pa, pb, yaw(k)));
                break;
            case 2:
                out.push_back(sim::MakeEllipsoid(pa, pb, yaw(k)));
                break;
            case 3:
                out.push_back(sim::MakeCylinder(pa, pb, radius(k)));
                break;
            default:
                throw std::invalid_argument("objects: unknown shape code " +
                                            std::to_string(shape(k)));
        }
    }
    return out;
}

std::vector<sim::Appearance> Looks(const In1<std::uint8_t>& material, const In1<float>& density,
                                   const In1<std::uint8_t>& truth_low,
                                   const In1<std::uint8_t>& truth_high, const In1<float>& split) {
    const size_t n = material.shape(0);
    Expect(density.shape(0) == n && truth_low.shape(0) == n && truth_high.shape(0) == n &&
               split.shape(0) == n,
           "objects: material, density, truth_low, truth_high, split must have equal length");
    std::vector<sim::Appearance> out(n);
    for (size_t k = 0; k < n; ++k) {
        out[k] = {material(k), density(k), truth_low(k), truth_high(k), split(k)};
    }
    return out;
}

sim::Rigid PoseOf(const nb::ndarray<const double, nb::shape<4, 4>, nb::device::cpu>& m) {
    sim::Rigid p;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) p.r[3 * r + c] = m(r, c);
    }
    p.t = {m(0, 3), m(1, 3), m(2, 3)};
    return p;
}

nb::dict Cast(const sim::World& w, const In2<double>& origins, const In2<double>& dirs,
              double t_max, std::uint64_t key) {
    const size_t n = origins.shape(0);
    Expect(origins.shape(1) == 3 && dirs.shape(0) == n && dirs.shape(1) == 3,
           "cast: origins and directions must both be (N, 3)");
    std::vector<double> t(n);
    std::vector<std::int32_t> source(n);
    std::vector<std::uint8_t> material(n), truth(n);
    {
        nb::gil_scoped_release release;
        for (size_t i = 0; i < n; ++i) {
            const sim::Vec3 d{dirs(i, 0), dirs(i, 1), dirs(i, 2)};
            const sim::Ray ray{{origins(i, 0), origins(i, 1), origins(i, 2)}, sim::Normalized(d)};
            const sim::Hit h = w.Cast(ray, t_max, sim::RayKey(key, i));
            t[i] = h.t;
            source[i] = h.source;
            material[i] = h.material;
            truth[i] = h.truth;
        }
    }
    nb::dict out;
    out["t"] = ToNumpy(std::move(t), {n});
    out["source"] = ToNumpy(std::move(source), {n});
    out["material"] = ToNumpy(std::move(material), {n});
    out["truth"] = ToNumpy(std::move(truth), {n});
    return out;
}

nb::dict Scan(const sim::World& w, const sim::SensorModel& model,
              const nb::ndarray<const double, nb::shape<4, 4>, nb::device::cpu>& pose, double t,
              std::uint64_t seed, std::int32_t column_base) {
    sim::ScanPoints p;
    const sim::Rigid world_T_mount = PoseOf(pose);
    {
        nb::gil_scoped_release release;
        sim::CastScan(w, model, world_T_mount, t, sim::ScanKey(seed, t), column_base, &p);
    }
    const size_t n = p.size();
    nb::dict out;
    out["points"] = ToNumpy(std::move(p.xyz), {n, 3});
    out["range"] = ToNumpy(std::move(p.range), {n});
    out["time"] = ToNumpy(std::move(p.time), {n});
    out["pan"] = ToNumpy(std::move(p.pan), {n});
    out["column"] = ToNumpy(std::move(p.column), {n});
    out["ring"] = ToNumpy(std::move(p.ring), {n});
    out["object"] = ToNumpy(std::move(p.source), {n});
    out["material"] = ToNumpy(std::move(p.material), {n});
    out["truth"] = ToNumpy(std::move(p.truth), {n});
    return out;
}

nb::dict Truth(const sim::World& w, double x0, double y0, double res, int nx, int ny, int samples) {
    sim::TruthRaster r;
    {
        nb::gil_scoped_release release;
        r = sim::RasterizeTruth(w, x0, y0, res, nx, ny, samples);
    }
    const auto rows = static_cast<size_t>(ny);
    const auto cols = static_cast<size_t>(nx);
    nb::dict out;
    out["obstacle"] = ToNumpy(std::move(r.obstacle), {rows, cols});
    out["ground_height"] = ToNumpy(std::move(r.ground), {rows, cols});
    out["vegetation_height"] = ToNumpy(std::move(r.vegetation), {rows, cols});
    out["surface_height"] = ToNumpy(std::move(r.surface), {rows, cols});
    return out;
}

nb::ndarray<nb::numpy, double> Heights(const sim::World& w, const In1<double>& x,
                                       const In1<double>& y) {
    Expect(x.shape(0) == y.shape(0), "height: x and y must have equal length");
    std::vector<double> z(x.shape(0));
    for (size_t i = 0; i < z.size(); ++i) z[i] = w.terrain().Height(x(i), y(i));
    return ToNumpy(std::move(z), {x.shape(0)});
}

}  // namespace

NB_MODULE(_sim, m) {
    m.doc() = "undergrowth simulator ray casting (use `undergrowth.sim`, not this module)";

    nb::class_<sim::SensorModel>(m, "SensorModel", "Beam table, timing, pan, range, noise")
        .def(nb::init<>())
        .def(nb::init<const sim::SensorModel&>())
        .def_rw("name", &sim::SensorModel::name)
        .def_rw("elevation", &sim::SensorModel::elevation, "[rad] per ring, ring 0 the top")
        .def_rw("columns", &sim::SensorModel::columns)
        .def_rw("period", &sim::SensorModel::period, "[s]")
        .def_rw("min_range", &sim::SensorModel::min_range, "[m]")
        .def_rw("max_range", &sim::SensorModel::max_range, "[m]")
        .def_rw("range_noise", &sim::SensorModel::range_noise, "[m] standard deviation")
        .def_rw("dropout", &sim::SensorModel::dropout, "probability a return is lost")
        .def_rw("pan_amplitude", &sim::SensorModel::pan_amplitude, "[rad]")
        .def_rw("pan_period", &sim::SensorModel::pan_period, "[s]")
        .def_rw("pan_sine", &sim::SensorModel::pan_sine)
        .def("pan", &sim::SensorModel::Pan, "t"_a, "pan angle [rad] at time t [s]")
        .def("azimuth", &sim::SensorModel::Azimuth, "column"_a, "[rad] before the pan")
        .def("validate", [](const sim::SensorModel& s) { sim::Validate(s); });

    m.def("builtin_sensor", &sim::BuiltinSensor, "name"_a);
    m.def("builtin_sensor_names", &sim::BuiltinSensorNames);
    m.def("lms291_pan", &sim::Lms291Pan, "resolution_deg"_a = 0.5);

    nb::class_<sim::World>(m, "World", "Terrain and objects, ready to cast rays")
        .def(
            "__init__",
            [](sim::World* self, double x0, double y0, double resolution, const In2<float>& height,
               const In2<std::uint8_t>& truth, const In2<float>& veg_height,
               const In2<float>& veg_density, const In2<std::uint8_t>& veg_material,
               const In1<std::uint8_t>& shape, const In2<double>& a, const In2<double>& b,
               const In1<double>& radius, const In1<double>& yaw, const In1<std::uint8_t>& material,
               const In1<float>& density, const In1<std::uint8_t>& truth_low,
               const In1<std::uint8_t>& truth_high, const In1<float>& split,
               const In1<float>& return_probability, int ground_material, double grid_cell) {
                Expect(ground_material >= 0 && ground_material < 256, "ground material id");
                new (self)
                    sim::World(sim::Heightfield(Terrain(x0, y0, resolution, height, truth,
                                                        veg_height, veg_density, veg_material)),
                               Shapes(shape, a, b, radius, yaw),
                               Looks(material, density, truth_low, truth_high, split),
                               Copy<float>(return_probability),
                               static_cast<std::uint8_t>(ground_material), grid_cell);
            },
            "x0"_a, "y0"_a, "resolution"_a, "height"_a, "truth"_a, "veg_height"_a, "veg_density"_a,
            "veg_material"_a, "shape"_a, "a"_a, "b"_a, "radius"_a, "yaw"_a, "material"_a,
            "density"_a, "truth_low"_a, "truth_high"_a, "split"_a, "return_probability"_a,
            "ground_material"_a, "grid_cell"_a = 1.0)
        .def("cast", &Cast, "origins"_a, "directions"_a, "t_max"_a, "key"_a)
        .def("scan", &Scan, "model"_a, "pose"_a, "t"_a, "seed"_a, "column_base"_a = 0)
        .def("truth", &Truth, "x0"_a, "y0"_a, "resolution"_a, "nx"_a, "ny"_a, "samples"_a)
        .def("height", &Heights, "x"_a, "y"_a)
        .def_prop_ro("objects", [](const sim::World& w) { return w.shapes().size(); })
        .def_prop_ro("top", [](const sim::World& w) { return w.terrain().Top(); });
}
