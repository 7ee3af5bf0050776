// Reading the map: the vegetation estimate of a part and the summary of a field.
//
// The rule that combines the scans' verdict with the voxel statistics (documented in the
// README): for a part in slot k with its voxels over [bottom, top], n = hits + passes there and
// p = passes / n. With s = 1 for the vegetation slot and 0 for the solid slot (the scans'
// verdict) and w = map.scan_weight,
//     vegetation = (w s + n min(1, p / map.permeable_share)) / (w + n).
// A part is flexible when vegetation >= 0.5: vegetation parts that beams never pass turn
// TACTILE, TACTILE parts that beams keep passing turn VEGETATION. Critical types never change:
// the paper keeps overhangs and insurmountable structure critical even if flexible (but see the
// critical share below).
//
// An OVERHANGING or INSURMOUNTABLE part whose bottom lies above the robot (config SkyMin: its
// height and the scan's sky margin) over the field's ground as known when the map is read is
// HARMLESS_OVERHANG: parts keep world elevations (see map_update.cpp), so a canopy a scan put
// low over a wrong surface rises to its height once the field's ground is seen.
//
// A ground-contact (solid) part of type INSURMOUNTABLE, of whose returns, over all scans, fewer
// than map.critical_share were judged critical by their scans, reads as TACTILE (and then
// flexible or solid by the rule above). A part's type is the most severe seen, and one scan in
// twenty that chains a bush to the canopy above it (the tree rule) would otherwise make it
// critical for good. A trunk's field holds mostly trunk returns. An INSURMOUNTABLE or STEP
// ground-contact part also needs map.critical_votes critical returns in all (2 by default):
// in grass, one return that a scan called a rise or chained to a canopy made a field critical
// for good. NEGATIVE parts are exempt: a ditch's rim seen once is often all there is of it. STEP
// parts are exempt from the share (a ledge's face gives few returns against the grass on it);
// instead a STEP part reads as TACTILE where the ground around it, as the map knows it, does not
// step (LevelAround): a grass front or a rock's face that a scan from afar called a rise. Obstacles
// the bumper found (MarkCritical) stay critical.
//
// A ground-contact part (vegetation, or TACTILE after the rules above) that lies wholly above
// the robot (SkyMin) over the field's ground as known when the map is read is HARMLESS_OVERHANG,
// as critical parts are: its scans saw it over a surface since found wrong. Otherwise the robot
// creeps to test with its bumper a canopy's stray return 5 m up.
//
// An OVERHANGING part whose bottom lies no more than one voxel above the top of the field's
// ground-contact structure (its vegetation or TACTILE part) overhangs nothing: it is the upper
// part of that structure (a bush's bulging fringe, seen with free space beneath it in one
// scan and the bush's body beneath it in another) and is read as that structure. A branch
// over grass keeps its gap, and its type.
#include <algorithm>
#include <cmath>
#include <limits>

#include "undergrowth/memory/grid_map.hpp"

namespace undergrowth::memory {
namespace {

float RateType(Obstacle o, float top, const Config& c) {
    if (IsCritical(o)) return 1.0F;
    const float rel = std::min(1.0F, std::max(0.0F, top / static_cast<float>(c.vehicle.height)));
    if (o == Obstacle::kVegetation) return 0.10F + 0.35F * rel;
    if (o == Obstacle::kTactile) return 0.50F + 0.45F * rel;
    return 0.0F;
}

float RateGround(const GroundInfo& g, const Config& c) {
    if (g.scans == 0) return 0.0F;
    const float rough = std::isfinite(g.roughness)
                            ? std::sqrt(g.roughness) / static_cast<float>(c.rating.roughness_ref)
                            : 0.0F;
    const float slope =
        std::isfinite(g.slope)
            ? std::abs(std::tan(g.slope)) / static_cast<float>(std::tan(c.vehicle.ClimbLimit()))
            : 0.0F;
    return 0.49F * std::min(1.0F, std::max(rough, slope));
}

// [m] world z a part's heights are read over: the field's ground if known, else the scan's.
float GroundOf(const Field& f, const ObjectPart& part) {
    return std::isfinite(f.ground.elevation) ? f.ground.elevation : part.z_ground;
}

}  // namespace

float GridMap::Bottom(const Field& f, const ObjectPart& part) const {
    return part.z_bottom - GroundOf(f, part);
}

float GridMap::Top(const Field& f, const ObjectPart& part) const {
    return part.z_top - GroundOf(f, part);
}

bool GridMap::RestsOnContact(const Field& f, const ObjectPart& overhang) const {
    // A branch, not the top of what is below: thin, and nearly all its returns called critical
    // (a bush's top seen apart from the bush has few such votes: its scans mostly joined it to
    // the bush).
    const MapParams& mp = config_.map;
    if (overhang.critical >= mp.branch_votes &&
        static_cast<double>(overhang.critical) >=
            mp.branch_share * static_cast<double>(overhang.hits) &&
        overhang.z_top - overhang.z_bottom <= static_cast<float>(mp.branch_thickness)) {
        return false;
    }
    const ObjectPart& veg = f.parts[static_cast<int>(Slot::kVegetation)];
    const ObjectPart& solid = f.parts[static_cast<int>(Slot::kSolid)];
    float top = -std::numeric_limits<float>::infinity();
    if (!veg.Empty()) top = std::max(top, Top(f, veg));
    if (!solid.Empty() && !IsCritical(solid.type)) top = std::max(top, Top(f, solid));
    return Bottom(f, overhang) <= top + static_cast<float>(vsize_);
}

// True when the ground of the field and of the fields up to two away in each direction (0.4 m
// with 0.2 m fields) is known, and every ground known within a metre lies within the wheels'
// step of the field's, allowing for that ground's slope over the distance: the terrain itself
// does not step here. (Unseen ground next to it may be the floor of a ditch whose far wall
// this is.)
bool GridMap::LevelAround(Index idx) const {
    const float z = fields_[Storage(idx)].ground.elevation;
    if (!std::isfinite(z)) return false;
    const auto step = static_cast<float>(config_.vehicle.max_step);
    const auto close = static_cast<float>(2.0 * res_ * std::sqrt(2.0) + 1e-6);  // the 5 x 5
    bool level = true;
    ForFieldsWithinAMetre(idx, [&](std::size_t nb, float d) {
        const GroundInfo& g = fields_[nb].ground;
        if (!std::isfinite(g.elevation)) {
            if (d <= close) level = false;
            return;
        }
        const float fall = std::isfinite(g.slope) ? std::abs(std::tan(g.slope)) : 0.0F;
        if (std::abs(g.elevation - z) > step + fall * d) level = false;
    });
    return level;
}

float GridMap::Vegetation(const Field& f, int slot, std::size_t s, float* permeability) const {
    const ObjectPart& part = f.parts[slot];
    // Clamped in double before the casts: a part's heights come from the caller's data.
    const double top = vox_ - 1;
    const double lo = std::max(0.0F, Bottom(f, part));
    const double hi = Top(f, part);
    const int k0 = static_cast<int>(std::min(top + 1.0, std::max(0.0, std::floor(lo / vsize_))));
    const int k1 = static_cast<int>(std::min(top, std::max(-1.0, std::floor(hi / vsize_))));
    double hits = 0.0;
    double passes = 0.0;
    for (int k = k0; k <= k1; ++k) {
        hits += hits_[s * vox_ + k];
        passes += passes_[s * vox_ + k];
    }
    const double n = hits + passes;
    *permeability = n > 0.0 ? static_cast<float>(passes / n) : std::nanf("");
    const double verdict = slot == static_cast<int>(Slot::kVegetation) ? 1.0 : 0.0;
    const double flexible = n > 0.0 ? std::min(1.0, passes / n / config_.map.permeable_share) : 0.0;
    const double w = config_.map.scan_weight;
    return static_cast<float>((w * verdict + n * flexible) / std::max(1e-9, w + n));
}

Obstacle GridMap::EffectiveType(Index idx, int slot, float* vegetation, float* permeability) const {
    const std::size_t s = Storage(idx);
    const ObjectPart& part = fields_[s].parts[slot];
    float v = std::nanf("");
    float p = std::nanf("");
    Obstacle type = part.Empty() ? Obstacle::kNone : part.type;
    // A ground-contact part that few of its returns called critical is the structure the rest
    // of them saw (a bush one scan chained to the canopy above it), to be tested, not avoided.
    if (slot == static_cast<int>(Slot::kSolid) && !part.marked &&
        type == Obstacle::kInsurmountable &&
        static_cast<double>(part.critical) <
            config_.map.critical_share * static_cast<double>(part.hits)) {
        type = Obstacle::kTactile;
    }
    // A ground-contact part with fewer critical returns than map.critical_votes, all scans
    // together, is structure to test as well: one return in grass called a rise or chained to
    // the canopy is no wall, and a trunk or a ledge gives many. (Holes are exempt: a ditch's
    // rim and far wall seen once are often all there is to see of it; see the README.)
    if (slot == static_cast<int>(Slot::kSolid) && !part.marked &&
        (type == Obstacle::kInsurmountable || type == Obstacle::kStep) &&
        part.critical < config_.map.critical_votes) {
        type = Obstacle::kTactile;
    }
    // A STEP over ground that does not step (a grass front or a rock's face seen from afar, the
    // ground around it since seen level) is structure to be tested.
    if (slot == static_cast<int>(Slot::kSolid) && !part.marked && type == Obstacle::kStep &&
        LevelAround(idx)) {
        type = Obstacle::kTactile;
    }
    if (type == Obstacle::kOverhanging && RestsOnContact(fields_[s], part)) type = Obstacle::kNone;
    // Structure that starts above the robot over the ground as now known (a canopy's underside
    // that a scan saw over a surface too high) is overhead: harmless.
    if ((type == Obstacle::kOverhanging || type == Obstacle::kInsurmountable) &&
        Bottom(fields_[s], part) > static_cast<float>(config_.SkyMin())) {
        type = Obstacle::kHarmlessOverhang;
    }
    const bool contact =
        !part.Empty() && (slot == static_cast<int>(Slot::kVegetation) ||
                          (slot == static_cast<int>(Slot::kSolid) && type == Obstacle::kTactile));
    // Ground-contact structure wholly above the robot over the field's ground as now known is
    // overhead (a canopy's return a scan saw over a surface too low): nothing to test with the
    // bumper.
    if (contact && !part.marked && std::isfinite(fields_[s].ground.elevation) &&
        Bottom(fields_[s], part) > static_cast<float>(config_.SkyMin())) {
        type = Obstacle::kHarmlessOverhang;
    }
    if (contact && type != Obstacle::kHarmlessOverhang) {
        v = Vegetation(fields_[s], slot, s, &p);
        type = v >= 0.5F ? Obstacle::kVegetation : Obstacle::kTactile;
    }
    if (vegetation != nullptr) *vegetation = v;
    if (permeability != nullptr) *permeability = p;
    return type;
}

std::uint32_t GridMap::Kinds(Index idx) const {
    std::uint32_t bits = 0;
    for (int k = 0; k < kSlots; ++k) {
        const Obstacle t = EffectiveType(idx, k);
        if (t != Obstacle::kNone) bits |= 1U << static_cast<unsigned>(t);
    }
    return bits;
}

FieldSummary GridMap::Summary(Index idx) const {
    FieldSummary out;
    const Field& f = fields_[Storage(idx)];
    out.known = f.Known();
    if (!out.known) return out;
    out.rating = RateGround(f.ground, config_);
    for (int k = 0; k < kSlots; ++k) {
        const ObjectPart& part = f.parts[k];
        if (part.Empty()) continue;
        float vegetation = std::nanf("");
        float permeability = std::nanf("");
        const Obstacle type = EffectiveType(idx, k, &vegetation, &permeability);
        if (type == Obstacle::kNone) continue;  // an overhang resting on the structure below
        const float top = Top(f, part);
        out.rating = std::max(out.rating, RateType(type, top, config_));
        if (Severity(type) > Severity(out.type)) {
            out.type = type;
            out.vegetation = vegetation;
            out.permeability = permeability;
            out.top = top;
            out.object = Find(part.object);
        }
    }
    return out;
}

}  // namespace undergrowth::memory
