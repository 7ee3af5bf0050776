// Filling the map (paper Sec. VI-B).
//
// Newer evidence updates older as follows. Ground: the first scan sets a field's elevation,
// slope and roughness; each later scan moves them by map.ground_update towards its own
// (exponential update). Obstacle parts: a slot keeps the union of all evidence, lowest bottom
// and highest top, and the most severe type seen; returns accumulate in `hits`. Bottom and top
// are kept as world elevations and read over the field's ground as it is known when the map
// is read (GridMap::Bottom), not over the ground of the scan that saw them: a scan whose
// surface stepped onto a canopy's underside from afar put the canopy's returns below the
// robot's height, and once the field's ground is seen they read as high as they are. Flexible or
// solid is then decided afresh whenever the map is read, from the scans' verdict and the voxel
// statistics together (see Summary), so a bush that beams keep passing turns from TACTILE to
// VEGETATION as the passes accumulate, and a "grass" that never lets a beam through turns
// TACTILE. One exception to the union: a NEGATIVE part stands for a floor nobody saw, so it is
// refuted, and cleared, once the scans since it was last seen have put three returns of
// unflagged ground into the field, each scan's at a height no lower than half the wheels' step
// below the highest ground known within a metre, allowing for that ground's slope
// (RefuteNegative). A scan that flags the field again, or sees ground lower than that there,
// starts the count over. Grass shadows and the far side of a crest seen from afar thus vanish
// once the robot sees them; the floor of a real ditch lies deeper, and its returns are flagged.
//
// A scan's ground that floats: seen from afar, the surface search can climb onto the underside
// of a canopy over tall grass, and the canopy's returns come out as GROUND 2-3 m over the real
// ground. A field whose ground this scan puts above the sensor and more than the robot's
// height over the lowest ground known within a metre (the map's and this scan's, each raised
// by its own slope over the distance, as for RefuteNegative) does not take that ground, and
// its parts are read over that lowest ground instead of the scan's surface
// (DropFloatingGround). On a hill the neighbours' slopes carry their ground up with it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "undergrowth/core/limits.hpp"
#include "undergrowth/memory/grid_map.hpp"

namespace undergrowth::memory {

namespace {

std::uint16_t Saturate(int v) { return static_cast<std::uint16_t>(std::min(v, 65535)); }

// Throws, before anything is written, if the frame cannot be inserted as a whole.
void CheckFrame(const MapFrame& f) {
    if (!InWorld(f.sensor.x, f.sensor.y, f.sensor.z)) {
        std::ostringstream os;
        os << "insert: sensor (" << f.sensor.x << ", " << f.sensor.y << ", " << f.sensor.z
           << ") must be finite and within " << kMaxCoordinate << " m of the origin";
        throw std::invalid_argument(os.str());
    }
    if (!std::isfinite(f.stamp)) throw std::invalid_argument("insert: stamp must be finite");
    for (std::size_t i = 0; i < f.n; ++i) {
        if (f.label[i] > static_cast<std::uint8_t>(PointClass::kSky) ||
            f.obstacle[i] > static_cast<std::uint8_t>(Obstacle::kStep)) {
            std::ostringstream os;
            os << "insert: point " << i << " has label " << int{f.label[i]} << " and obstacle "
               << int{f.obstacle[i]} << "; PointClass is 0..5, Obstacle 0..7";
            throw std::invalid_argument(os.str());
        }
    }
}

// A world point the map can use: finite and within kMaxCoordinate (z too).
bool Usable(const float* p) { return InWorld(p[0], p[1], p[2]); }

}  // namespace

void GridMap::Accumulate(const MapFrame& f) {
    cell_of_.resize(fields_.size(), -1);
    for (std::size_t i = 0; i < f.n; ++i) {
        const float* p = f.xyz + 3 * i;
        Index idx;
        if (!Usable(p) || !IndexOf(p[0], p[1], &idx)) continue;
        const auto label = static_cast<PointClass>(f.label[i]);
        const auto obstacle = static_cast<Obstacle>(f.obstacle[i]);
        if (label == PointClass::kUnknown) continue;
        const std::size_t s = Storage(idx);
        std::int32_t& k = cell_of_[s];
        if (k < 0) {  // the field's first return of this frame
            k = static_cast<std::int32_t>(cells_.size());
            cells_.emplace_back();
            touched_.push_back(s);
        }
        Cell& cell = cells_[static_cast<std::size_t>(k)];
        if (obstacle == Obstacle::kNone && label == PointClass::kGround) {
            cell.z += p[2];
            ++cell.ground;
            if (std::isfinite(f.slope[i])) {
                cell.slope += f.slope[i];
                ++cell.slopes;
            }
            if (std::isfinite(f.roughness[i])) {
                cell.rough += f.roughness[i];
                ++cell.roughs;
            }
            continue;
        }
        if (obstacle == Obstacle::kNone || !InWorld(f.height[i])) continue;  // NaN or absurd
        Cell::Part& part = cell.parts[static_cast<int>(SlotOf(obstacle))];
        if (p[2] < part.lo) {
            part.lo = p[2];
            part.ground = p[2] - f.height[i];
        }
        part.hi = std::max(part.hi, p[2]);
        ++part.count;
        part.critical += IsCritical(obstacle) ? 1 : 0;
        if (Severity(obstacle) > Severity(part.type)) part.type = obstacle;
        if (part.cluster < 0) part.cluster = f.cluster[i];
    }
}

float GridMap::GroundFloorNear(Index idx) const {
    const std::size_t self = Storage(idx);
    float lowest = std::numeric_limits<float>::infinity();
    ForFieldsWithinAMetre(idx, [&](std::size_t s, float d) {
        if (s == self) return;
        const GroundInfo& g = fields_[s].ground;
        if (std::isfinite(g.elevation)) {
            const float rise = std::isfinite(g.slope) ? std::abs(std::tan(g.slope)) : 0.0F;
            lowest = std::min(lowest, g.elevation + rise * d);
        }
        const std::int32_t k = cell_of_[s];
        if (k < 0) return;
        const Cell& cell = cells_[static_cast<std::size_t>(k)];
        if (cell.ground > 0 && !cell.floating) {
            const float slope =
                cell.slopes > 0 ? static_cast<float>(cell.slope / cell.slopes) : 0.0F;
            lowest = std::min(
                lowest, static_cast<float>(cell.z / cell.ground) + std::abs(std::tan(slope)) * d);
        }
    });
    return lowest;
}

void GridMap::DropFloatingGround(double sensor_z) {
    const auto height = static_cast<float>(config_.vehicle.height);
    for (std::size_t k = 0; k < touched_.size(); ++k) {
        const std::size_t s = touched_[k];
        Cell& cell = cells_[k];
        const float z = cell.ground > 0 ? static_cast<float>(cell.z / cell.ground)
                                        : -std::numeric_limits<float>::infinity();
        float surface = -std::numeric_limits<float>::infinity();  // under the parts
        for (const Cell::Part& part : cell.parts) {
            if (part.count > 0) surface = std::max(surface, part.ground);
        }
        if (!(std::max(z, surface) > sensor_z)) continue;  // the usual case: no search
        const float floor = GroundFloorNear(IndexOfStorage(s));
        if (!std::isfinite(floor)) continue;
        if (z > sensor_z && z > floor + height) cell.floating = true;
        for (Cell::Part& part : cell.parts) {
            if (part.count > 0 && part.ground > sensor_z && part.ground > floor + height) {
                part.ground = floor;
            }
        }
    }
}

void GridMap::UpdateGround(std::size_t s, const Cell& cell, double stamp) {
    if (cell.ground == 0 || cell.floating) return;
    GroundInfo& g = fields_[s].ground;
    const auto z = static_cast<float>(cell.z / cell.ground);
    const float w = g.scans == 0 ? 1.0F : static_cast<float>(config_.map.ground_update);
    auto blend = [w](float old, float now) {
        return std::isfinite(old) ? old + w * (now - old) : now;
    };
    g.elevation = blend(g.elevation, z);
    ground_z_[s] = g.elevation;
    if (cell.slopes > 0) g.slope = blend(g.slope, static_cast<float>(cell.slope / cell.slopes));
    if (cell.roughs > 0) {
        g.roughness = blend(g.roughness, static_cast<float>(cell.rough / cell.roughs));
    }
    g.stamp = static_cast<float>(stamp);
    g.scans = Saturate(g.scans + 1);
}

void GridMap::UpdateParts(Index idx, std::size_t s, const Cell& cell, double stamp) {
    const std::int64_t element = ElementOf(idx);
    for (int k = 0; k < kSlots; ++k) {
        const Cell::Part& seen = cell.parts[k];
        if (seen.count == 0) continue;
        // Fields of one cluster of one scan are always grouped (within an element).
        std::int32_t object = -1;
        if (seen.cluster >= 0) {
            const std::int64_t key = (static_cast<std::int64_t>(seen.cluster) << 40) ^ element;
            auto [it, fresh] = cluster_objects_.try_emplace(key, -1);
            if (fresh) it->second = NewObject(element);
            object = it->second;
        } else {
            object = NewObject(element);
        }
        ObjectPart& part = fields_[s].parts[k];
        if (part.Empty()) {
            part.object = object;
            part.z_bottom = seen.lo;
            part.z_top = seen.hi;
            part.z_ground = seen.ground;
            part.type = seen.type;
            part.hits = 0;
            part.critical = 0;
        } else {
            Join(part.object, object);
            if (seen.lo < part.z_bottom) {
                part.z_bottom = seen.lo;
                part.z_ground = seen.ground;
            }
            part.z_top = std::max(part.z_top, seen.hi);
            if (Severity(seen.type) > Severity(part.type)) part.type = seen.type;
        }
        if (part.hits + seen.count > 65535) {  // halve both: the share is what counts
            part.hits = static_cast<std::uint16_t>(part.hits / 2);
            part.critical = static_cast<std::uint16_t>(part.critical / 2);
        }
        part.hits = Saturate(part.hits + seen.count);
        part.critical = Saturate(part.critical + seen.critical);
        part.stamp = static_cast<float>(stamp);
        part.frame = frame_;
        GroupWithNeighbours(idx, k);
    }
}

void GridMap::RefuteNegative(Index idx, std::size_t s, const Cell& cell) {
    constexpr int kMinGround = 3;
    ObjectPart& part = fields_[s].parts[static_cast<int>(Slot::kNegative)];
    if (part.Empty()) return;
    if (cell.parts[static_cast<int>(Slot::kNegative)].count > 0) {
        part.refuting = 0;  // the hole seen again: start over
        return;
    }
    if (cell.ground == 0 || cell.floating) return;
    const float z = static_cast<float>(cell.z / cell.ground);
    const double max_step = config_.vehicle.max_step;
    float highest = -std::numeric_limits<float>::infinity();
    ForFieldsWithinAMetre(idx, [&](std::size_t nb, float d) {
        const GroundInfo& g = fields_[nb].ground;
        if (!std::isfinite(g.elevation)) return;
        // Where the ground slopes, a neighbour uphill lies higher by its slope.
        const float fall = std::isfinite(g.slope) ? std::abs(std::tan(g.slope)) : 0.0F;
        highest = std::max(highest, g.elevation - fall * d);
    });
    if (std::isfinite(highest) && z < highest - 0.5F * static_cast<float>(max_step)) {
        part.refuting = 0;  // a floor below what the wheels step down to: the hole is real
        return;
    }
    // Sums over scans: seen from afar, a panned scan puts one return into a field, not three.
    const int seen = part.refuting + cell.ground;
    if (seen >= kMinGround) {
        part = ObjectPart{};
    } else {
        part.refuting = static_cast<std::uint8_t>(seen);
    }
}

// Neighbouring fields of different scans are grouped if their obstacle characteristics agree:
// the same slot and the same type, inside the same element.
void GridMap::GroupWithNeighbours(Index idx, int slot) {
    const ObjectPart& me = At(idx).parts[slot];
    // The map's elements start at multiples of e_ fields (it is placed and scrolled by whole
    // elements), so two fields share an element when their rows and columns do, divided by e_:
    // what ElementOf tells, without its floating point.
    const int er = idx.row / e_;
    const int ec = idx.col / e_;
    for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
            const Index nb{idx.row + dr, idx.col + dc};
            if ((dr == 0 && dc == 0) || nb.row < 0 || nb.col < 0 || nb.row >= n_ || nb.col >= n_ ||
                nb.row / e_ != er || nb.col / e_ != ec) {
                continue;
            }
            const ObjectPart& other = At(nb).parts[slot];
            if (!other.Empty() && other.frame != frame_ && other.type == me.type) {
                Join(me.object, other.object);
            }
        }
    }
}

void GridMap::AddHit(std::size_t s, float height) {
    const double v = std::floor(height / vsize_);  // compared before the cast: no overflow
    if (!(v >= 0.0 && v < vox_)) return;
    const int k = static_cast<int>(v);
    std::uint16_t& h = hits_[s * vox_ + k];
    if (h == 65535) {  // keep the ratio when a counter saturates
        h /= 2;
        passes_[s * vox_ + k] /= 2;
    }
    ++h;
    element_hits_[StorageElement(s)] = 1;
}

void GridMap::Insert(const MapFrame& frame) {
    CheckFrame(frame);
    if (!placed_) Recentre(frame.sensor.x, frame.sensor.y);
    ++frame_;
    cluster_objects_.clear();
    Accumulate(frame);
    DropFloatingGround(frame.sensor.z);
    for (std::size_t k = 0; k < touched_.size(); ++k) {
        const std::size_t s = touched_[k];
        const Cell& cell = cells_[k];
        const Index idx = IndexOfStorage(s);
        UpdateGround(s, cell, frame.stamp);
        UpdateParts(idx, s, cell, frame.stamp);
    }
    for (std::size_t k = 0; k < touched_.size(); ++k) {  // after every field's ground is in
        RefuteNegative(IndexOfStorage(touched_[k]), touched_[k], cells_[k]);
    }
    for (std::size_t s : touched_) cell_of_[s] = -1;
    cells_.clear();
    touched_.clear();
    // Live objects are at most kSlots per field; compact when the ids run well past that.
    if (parent_.size() > 2 * kSlots * fields_.size() + 4096) {
        CompactObjects();
        cluster_objects_.clear();  // its ids are stale now, and only valid within this frame
    }
    // Voxel statistics: returns above the ground end in a voxel, beams before them pass.
    const float band = static_cast<float>(config_.scan.ground_band);
    const auto every = static_cast<std::size_t>(config_.map.trace_every);
    for (std::size_t i = 0; i < frame.n; i += every) {
        const float* p = frame.xyz + 3 * i;
        Index idx;
        if (!Usable(p) || !IndexOf(p[0], p[1], &idx)) continue;
        const std::size_t s = Storage(idx);
        const float ground = ground_z_[s];
        if (!std::isfinite(ground)) continue;
        const float h = p[2] - ground;
        if (h > band) AddHit(s, h);
    }
    TracePasses(frame);
}

}  // namespace undergrowth::memory
