// The short-term memory (paper Sec. VI): a robot-centred grid map whose axes are the world's,
// scrolled by whole elements so the robot stays in the centre, storing per field the ground
// (elevation, slope, roughness), obstacle parts grouped into objects, and voxel penetration
// statistics (the paper's future work).
//
// Indexing: a field index (row, col) counts from cell [0, 0] at Origin(): row along world y,
// col along world x, Resolution() [m] per field. Storage is a circular buffer: scrolling moves
// the origin by whole elements and clears only the rows or columns that wrap around.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "undergrowth/core/config.hpp"
#include "undergrowth/core/types.hpp"
#include "undergrowth/core/views.hpp"

namespace undergrowth::memory {

/// (row, col) of a field: row along world y, col along world x.
struct Index {
    int row = 0;
    int col = 0;
};

/// The four kinds of structure a field keeps apart (paper Sec. VI-B: traversable and obstacle
/// structure are never merged, and stack as separate objects in one field).
enum class Slot : std::uint8_t {
    kVegetation = 0,  ///< traversable structure: VEGETATION
    kSolid = 1,       ///< ground-contact obstacles: TACTILE, INSURMOUNTABLE, STEP
    kNegative = 2,    ///< NEGATIVE
    kOverhang = 3,    ///< OVERHANGING and HARMLESS_OVERHANG
};
constexpr int kSlots = 4;
Slot SlotOf(Obstacle o);

/// What a field knows of the load-bearing ground.
struct GroundInfo {
    float elevation = std::numeric_limits<float>::quiet_NaN();  ///< [m] world z
    float slope = std::numeric_limits<float>::quiet_NaN();      ///< [rad] along the columns seen
    float roughness = std::numeric_limits<float>::quiet_NaN();  ///< [m^2] variance
    float stamp = 0.0F;                                         ///< [s] last update
    std::uint16_t scans = 0;                                    ///< scans that saw it
};

/// One object's share of a field in one slot. Its returns are kept as world elevations and
/// read as heights over the field's ground as the map knows it now (``GridMap::Bottom``,
/// ``GridMap::Top``), so a better ground estimate corrects the parts seen over a wrong one.
struct ObjectPart {
    float z_bottom = 0.0F;  ///< [m] world z of its lowest return
    float z_top = 0.0F;     ///< [m] world z of its highest return
    /// [m] world z of the ground its lowest return was seen over (the scan's surface there):
    /// the reference while the field's own ground is unknown
    float z_ground = 0.0F;
    float stamp = 0.0F;        ///< [s] last observation
    std::int32_t object = -1;  ///< object id; -1: the slot is empty
    std::uint32_t frame = 0;   ///< frame counter of the last observation
    std::uint16_t hits = 0;    ///< returns seen in it, all scans (halved with `critical`)
    /// of those, the returns the scans judged critical (see GridMap::EffectiveType)
    std::uint16_t critical = 0;
    Obstacle type = Obstacle::kNone;
    bool marked = false;  ///< a critical obstacle the bumper found (GridMap::MarkCritical)
    /// NEGATIVE slot: returns of level, unflagged ground the scans have put into the field since
    /// the last evidence of a hole there (GridMap::RefuteNegative)
    std::uint8_t refuting = 0;

    bool Empty() const { return object < 0; }
};

struct Field {
    GroundInfo ground;
    std::array<ObjectPart, kSlots> parts;
    bool Known() const {
        if (ground.scans > 0) return true;
        for (const ObjectPart& p : parts) {
            if (!p.Empty()) return true;
        }
        return false;
    }
};

/// One analysed frame in world coordinates, as the map takes it (all arrays of length n).
struct MapFrame {
    const float* xyz = nullptr;  ///< (n, 3) row-major world points [m]
    std::size_t n = 0;
    const std::uint8_t* label = nullptr;     ///< PointClass
    const std::uint8_t* obstacle = nullptr;  ///< Obstacle
    const std::int32_t* cluster = nullptr;   ///< per-frame cluster ids, -1 none
    const float* height = nullptr;           ///< [m] over the load-bearing surface
    const float* slope = nullptr;            ///< [rad] surface slope at ground points, NaN else
    const float* roughness = nullptr;        ///< [m^2] at ground points, NaN else
    Vec3 sensor;                             ///< [m] world sensor origin
    double stamp = 0.0;                      ///< [s]
};

/// Per-frame accumulation of the returns that fall into one field (internal to GridMap).
struct FrameCell {
    struct Part {
        float lo = std::numeric_limits<float>::infinity();  ///< [m] world z
        float hi = -std::numeric_limits<float>::infinity();
        float ground = 0.0F;  ///< [m] world z of the scan's surface under the lowest return
        int count = 0;
        int critical = 0;  ///< of count, returns of a critical type
        Obstacle type = Obstacle::kNone;
        std::int32_t cluster = -1;
    };
    double z = 0.0;
    double slope = 0.0;
    double rough = 0.0;
    int ground = 0;
    int slopes = 0;
    int roughs = 0;
    std::array<Part, kSlots> parts;
    bool floating = false;  ///< its ground floats over the ground around it: not ground
};

/// What the behaviours see of a field: its worst part after the vegetation estimate.
struct FieldSummary {
    bool known = false;
    Obstacle type = Obstacle::kNone;  ///< effective type of the worst part
    float rating = 0.0F;              ///< max of the parts' ratings and the ground's
    float vegetation = std::numeric_limits<float>::quiet_NaN();  ///< estimate of the worst part
    float permeability = std::numeric_limits<float>::quiet_NaN();
    float top = std::numeric_limits<float>::quiet_NaN();  ///< [m] over ground, worst part
    std::int32_t object = -1;
};

class GridMap {
public:
    /// Throws std::invalid_argument on an invalid configuration.
    explicit GridMap(const Config& config);

    // ---- geometry ------------------------------------------------------------------------
    int Size() const { return n_; }             ///< fields per side
    double Resolution() const { return res_; }  ///< [m] field side
    int ElementFields() const { return e_; }
    Vec3 Origin() const { return {ox_, oy_, 0.0}; }  ///< [m] world (x, y) of cell [0, 0]'s corner
    bool Placed() const { return placed_; }
    /// The field holding world (x, y); false (idx untouched) outside the map.
    bool IndexOf(double x, double y, Index* idx) const {
        if (!placed_) return false;
        const double c = (x - ox_) / res_;
        const double r = (y - oy_) / res_;
        // Range-checked before the casts (NaN fails too): for values >= 0 truncation floors.
        if (!(c >= 0.0 && c < n_ && r >= 0.0 && r < n_)) return false;
        idx->row = static_cast<int>(r);
        idx->col = static_cast<int>(c);
        return true;
    }
    /// [m] world (x, y) of the centre of a field.
    Vec3 CentreOf(Index idx) const;
    const Field& At(Index idx) const { return fields_[Storage(idx)]; }

    // ---- scrolling (VI-A) ----------------------------------------------------------------
    /// Keeps world (x, y) in the centre area; scrolls by whole elements when it leaves it.
    /// A jump farther than the map clears it. Returns the elements scrolled (0: none).
    int Recentre(double x, double y);
    void Clear();

    // ---- filling (VI-B) and voxel statistics ---------------------------------------------
    void Insert(const MapFrame& frame);
    /// Marks every field whose centre lies within `radius` [m] of world (x, y) [m] as holding
    /// a critical obstacle the sensors cannot see (e.g. a rock hidden in grass that the bumper
    /// found): its solid slot becomes INSURMOUNTABLE, from the ground up to the vehicle's
    /// height, at time `stamp` [s]. A map not yet placed is placed around (x, y). Returns the
    /// number of fields marked (0 if the disc lies outside the map or radius < 0).
    int MarkCritical(double x, double y, double radius, double stamp = 0.0);

    // ---- reading ---------------------------------------------------------------------------
    FieldSummary Summary(Index idx) const;
    /// [m] height over the field's ground (its elevation if known, else the ground the part
    /// was seen over) of a part's lowest and highest return.
    float Bottom(const Field& f, const ObjectPart& part) const;
    float Top(const Field& f, const ObjectPart& part) const;
    /// Effective type of the part in `slot` after the vegetation estimate (kNone if empty);
    /// optionally its vegetation estimate and permeability (NaN where they do not apply).
    Obstacle EffectiveType(Index idx, int slot, float* vegetation = nullptr,
                           float* permeability = nullptr) const;
    /// Bit k set when a part of effective type k is in the field.
    std::uint32_t Kinds(Index idx) const;
    /// Voxel counters of a field, voxel k covering [k, k + 1) voxel sizes over its ground.
    std::uint16_t VoxelHits(Index idx, int k) const { return hits_[Storage(idx) * vox_ + k]; }
    std::uint16_t VoxelPasses(Index idx, int k) const { return passes_[Storage(idx) * vox_ + k]; }
    int Voxels() const { return vox_; }
    double VoxelSize() const { return vsize_; }
    /// The object id after merging (union-find root), -1 for -1.
    std::int32_t Root(std::int32_t object) const;
    /// Memory held by the map [bytes].
    std::size_t Bytes() const;
    /// Object ids allocated (live and merged-away); bounded by compaction on long runs.
    std::size_t ObjectIds() const { return parent_.size(); }

private:
    using Cell = FrameCell;

    std::size_t Storage(Index idx) const {  // idx inside the map: 0 <= row, col < n_
        int r = idx.row + row0_;
        int c = idx.col + col0_;
        r -= r >= n_ ? n_ : 0;
        c -= c >= n_ ? n_ : 0;
        return static_cast<std::size_t>(r) * n_ + static_cast<std::size_t>(c);
    }
    /// The field index of a storage index (the inverse of Storage).
    Index IndexOfStorage(std::size_t s) const {
        const int sr = static_cast<int>(s / static_cast<std::size_t>(n_));
        const int sc = static_cast<int>(s % static_cast<std::size_t>(n_));
        return {(sr - row0_ + n_) % n_, (sc - col0_ + n_) % n_};
    }
    /// Calls visit(storage, distance [m]) for every field within a metre of idx (idx itself
    /// at distance 0), inside the map.
    template <class Visit>
    void ForFieldsWithinAMetre(Index idx, Visit visit) const {
        const int reach = std::max(1, static_cast<int>(std::lround(1.0 / res_)));
        for (int dr = -reach; dr <= reach; ++dr) {
            for (int dc = -reach; dc <= reach; ++dc) {
                const Index nb{idx.row + dr, idx.col + dc};
                if (nb.row < 0 || nb.col < 0 || nb.row >= n_ || nb.col >= n_) continue;
                visit(Storage(nb), static_cast<float>(res_ * std::hypot(dr, dc)));
            }
        }
    }
    /// World element of a field, packed: objects merge only inside one element (VI-B).
    std::int64_t ElementOf(Index idx) const;
    std::size_t StorageElement(std::size_t s) const;
    void ClearStorageRow(int r);
    void ClearStorageCol(int c);
    void ResetField(std::size_t s);
    void Place(double x, double y);

    void Accumulate(const MapFrame& frame);
    void UpdateGround(std::size_t s, const Cell& cell, double stamp);
    void UpdateParts(Index idx, std::size_t s, const Cell& cell, double stamp);
    void GroupWithNeighbours(Index idx, int slot);
    void RefuteNegative(Index idx, std::size_t s, const Cell& cell);
    // [m] world z of the lowest ground known within a metre of idx (the map's and this frame's,
    // each raised by its slope over the distance), the field itself excluded; +inf if none.
    float GroundFloorNear(Index idx) const;
    // Drops this frame's ground of fields it puts higher than the robot over the ground
    // known around them (see map_update.cpp), for fields seen above the sensor.
    void DropFloatingGround(double sensor_z);
    std::int32_t NewObject(std::int64_t element);
    void Join(std::int32_t a, std::int32_t b);
    std::int32_t Find(std::int32_t a) const;
    void CompactObjects();
    void AddHit(std::size_t s, float height);
    void TracePasses(const MapFrame& frame);
    void TraceBeam(const Vec3& from, const Vec3& to);
    void CountPassAt(std::size_t storage, float z0, float z1);
    // Whether any element holding a hit lies in field rows r0..r1, columns c0..c1 (either may
    // reach outside the map), from hit_sums_.
    bool BoxHoldsHits(long r0, long r1, long c0, long c1) const;
    float Vegetation(const Field& f, int slot, std::size_t s, float* permeability) const;
    // Whether an OVERHANGING part starts within a voxel of the top of the field's
    // ground-contact structure (then it is that structure's upper part), unless it is a branch
    // (thin, and its scans called it critical: map.branch_votes, branch_share, branch_thickness).
    bool RestsOnContact(const Field& f, const ObjectPart& overhang) const;
    bool LevelAround(Index idx) const;

    Config config_;
    int n_ = 200;
    int e_ = 5;
    double res_ = 0.2;
    double ox_ = 0.0;
    double oy_ = 0.0;
    int row0_ = 0;  // storage row of field row 0
    int col0_ = 0;
    bool placed_ = false;
    int vox_ = 10;
    double vsize_ = 0.2;
    std::uint32_t frame_ = 0;

    std::vector<Field> fields_;
    // StorageElement's parts by storage row and column, tables instead of divisions.
    std::vector<std::size_t> element_of_row_;
    std::vector<std::size_t> element_of_col_;
    std::vector<float> ground_z_;      // fields_[s].ground.elevation, compact for the voxel passes
    std::vector<std::uint16_t> hits_;  // voxel counters, Storage * vox_ + k
    std::vector<std::uint16_t> passes_;
    std::vector<std::uint8_t> element_hits_;    // per storage element: any voxel hit
    std::vector<std::int32_t> hit_sums_;        // summed-area table of them (TracePasses)
    mutable std::vector<std::int32_t> parent_;  // object forest
    std::vector<std::int64_t> object_element_;  // element of each object (merging stays inside)

    // This frame's evidence per field it touches: touched_[k] is the storage index of cells_[k],
    // cell_of_[storage] the k of a touched field, else -1. Compact, in the order the returns
    // arrive, so the returns of neighbouring columns find their fields' cells in the cache.
    std::vector<Cell> cells_;
    std::vector<std::size_t> touched_;
    std::vector<std::int32_t> cell_of_;
    std::unordered_map<std::int64_t, std::int32_t> cluster_objects_;
};

}  // namespace undergrowth::memory
