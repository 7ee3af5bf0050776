#include "undergrowth/core/config.hpp"

#include <sstream>
#include <type_traits>

namespace undergrowth {
namespace {

std::string Describe(const FieldInfo& f) {
    std::ostringstream os;
    const bool has_lo = std::isfinite(f.lo);
    const bool has_hi = std::isfinite(f.hi);
    if (has_lo && has_hi) {
        os << "must be in " << (f.lo_open ? "(" : "[") << f.lo << ", " << f.hi
           << (f.hi_open ? ")" : "]");
    } else if (has_lo) {
        os << "must be " << (f.lo_open ? "> " : ">= ") << f.lo;
    } else if (has_hi) {
        os << "must be " << (f.hi_open ? "< " : "<= ") << f.hi;
    } else {
        os << "must be finite";
    }
    return os.str();
}

bool InBounds(double v, const FieldInfo& f) {
    if (!std::isfinite(v)) return false;
    if (f.lo_open ? !(v > f.lo) : !(v >= f.lo)) return false;
    if (f.hi_open ? !(v < f.hi) : !(v <= f.hi)) return false;
    return true;
}

// Appends "section.key: <rule>, got <value>" for every field outside its bounds.
struct BoundsChecker {
    const char* section;
    std::vector<std::string>* errors;

    template <class T>
    void operator()(const T& value, const FieldInfo& f) const {
        if constexpr (std::is_same_v<T, bool>) {
            return;  // a bool is always valid
        } else {
            const double v = static_cast<double>(value);
            if (InBounds(v, f)) return;
            std::ostringstream os;
            os << section << "." << f.key << ": " << Describe(f) << ", got " << v;
            errors->push_back(os.str());
        }
    }
};

void CheckRelations(const Config& c, std::vector<std::string>* errors) {
    auto require = [errors](bool ok, const std::string& message) {
        if (!ok) errors->push_back(message);
    };
    require(c.scan.ground_band < c.vehicle.ground_clearance,
            "scan.ground_band: must be smaller than vehicle.ground_clearance, or NEAR_GROUND "
            "would be empty");
    require(c.vehicle.ground_clearance < c.vehicle.height,
            "vehicle.ground_clearance: must be smaller than vehicle.height");
    require(c.vehicle.bumper_top < c.vehicle.height,
            "vehicle.bumper_top: must be smaller than vehicle.height");
    require(c.scan.min_range < c.scan.max_range,
            "scan.min_range: must be smaller than scan.max_range");
    const double elements = c.map.size / c.map.ElementSize();
    require(std::abs(elements - std::round(elements)) < 1e-6 && std::round(elements) >= 3,
            "map.size: must be a whole number (3 or more) of elements of "
            "map.field_size * map.element_fields");
    require(c.map.FieldsPerSide() <= 4096, "map.size: at most 4096 fields per side");
    // The voxel counters: fields x voxels per field, two uint16 each.
    const double voxels = std::ceil(c.vehicle.height / c.map.voxel_size);
    const double fields = static_cast<double>(c.map.FieldsPerSide()) * c.map.FieldsPerSide();
    require(voxels <= 1024,
            "map.voxel_size: vehicle.height / map.voxel_size must give at most 1024 voxels per "
            "field");
    require(voxels > 1024 || fields * voxels <= 268435456.0,
            "map.voxel_size: the map's voxel counters would exceed 1 GiB (fields x voxels > "
            "2^28); use larger voxels or a smaller map");
    require(c.map.size >= 2.0 * c.map.ElementSize() + 2.0 * c.map.centre_margin,
            "map.centre_margin: the centre area must fit well inside the map");
}

}  // namespace

std::vector<std::string> Validate(const Config& config) {
    std::vector<std::string> errors;
    Config::Sections(config, [&errors](const char* name, const auto& section) {
        using Section = std::decay_t<decltype(section)>;
        Section::Fields(section, BoundsChecker{name, &errors});
    });
    if (errors.empty()) CheckRelations(config, &errors);
    return errors;
}

}  // namespace undergrowth
