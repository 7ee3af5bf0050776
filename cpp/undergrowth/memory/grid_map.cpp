#include "undergrowth/memory/grid_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "undergrowth/core/limits.hpp"

namespace undergrowth::memory {

Slot SlotOf(Obstacle o) {
    switch (o) {
        case Obstacle::kVegetation:
            return Slot::kVegetation;
        case Obstacle::kNegative:
            return Slot::kNegative;
        case Obstacle::kOverhanging:
        case Obstacle::kHarmlessOverhang:
            return Slot::kOverhang;
        default:
            return Slot::kSolid;
    }
}

GridMap::GridMap(const Config& config) : config_(config) {
    const std::vector<std::string> errors = Validate(config_);
    if (!errors.empty()) throw std::invalid_argument("invalid configuration: " + errors.front());
    n_ = config_.map.FieldsPerSide();
    e_ = config_.map.element_fields;
    res_ = config_.map.field_size;
    vsize_ = config_.map.voxel_size;
    vox_ = std::max(1, static_cast<int>(std::ceil(config_.vehicle.height / vsize_)));
    const std::size_t fields = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
    fields_.assign(fields, Field{});
    ground_z_.assign(fields, std::numeric_limits<float>::quiet_NaN());
    hits_.assign(fields * static_cast<std::size_t>(vox_), 0);
    passes_.assign(fields * static_cast<std::size_t>(vox_), 0);
    element_hits_.assign(fields / static_cast<std::size_t>(e_ * e_), 0);
    element_of_row_.resize(static_cast<std::size_t>(n_));
    element_of_col_.resize(static_cast<std::size_t>(n_));
    for (int k = 0; k < n_; ++k) {
        element_of_row_[static_cast<std::size_t>(k)] =
            static_cast<std::size_t>(k / e_) * static_cast<std::size_t>(n_ / e_);
        element_of_col_[static_cast<std::size_t>(k)] = static_cast<std::size_t>(k / e_);
    }
}

Vec3 GridMap::CentreOf(Index idx) const {
    return {ox_ + (idx.col + 0.5) * res_, oy_ + (idx.row + 0.5) * res_, 0.0};
}

std::int64_t GridMap::ElementOf(Index idx) const {
    const double elem = res_ * e_;
    const auto ex = static_cast<std::int64_t>(std::floor((ox_ + idx.col * res_) / elem + 1e-9));
    const auto ey = static_cast<std::int64_t>(std::floor((oy_ + idx.row * res_) / elem + 1e-9));
    return ex * 4294967296LL + (ey & 0xFFFFFFFFLL);
}

std::size_t GridMap::StorageElement(std::size_t s) const {
    const std::size_t r = s / static_cast<std::size_t>(n_);
    const std::size_t c = s % static_cast<std::size_t>(n_);
    return (r / e_) * static_cast<std::size_t>(n_ / e_) + c / e_;
}

void GridMap::ResetField(std::size_t s) {
    fields_[s] = Field{};
    ground_z_[s] = std::numeric_limits<float>::quiet_NaN();
    std::fill_n(hits_.begin() + static_cast<std::ptrdiff_t>(s * vox_), vox_, 0);
    std::fill_n(passes_.begin() + static_cast<std::ptrdiff_t>(s * vox_), vox_, 0);
}

void GridMap::ClearStorageRow(int r) {
    for (int c = 0; c < n_; ++c) ResetField(static_cast<std::size_t>(r) * n_ + c);
    for (int c = 0; c < n_; c += e_)
        element_hits_[StorageElement(static_cast<std::size_t>(r) * n_ + c)] = 0;
}

void GridMap::ClearStorageCol(int c) {
    for (int r = 0; r < n_; ++r) ResetField(static_cast<std::size_t>(r) * n_ + c);
    for (int r = 0; r < n_; r += e_)
        element_hits_[StorageElement(static_cast<std::size_t>(r) * n_ + c)] = 0;
}

void GridMap::Clear() {
    std::fill(fields_.begin(), fields_.end(), Field{});
    std::fill(ground_z_.begin(), ground_z_.end(), std::numeric_limits<float>::quiet_NaN());
    std::fill(hits_.begin(), hits_.end(), 0);
    std::fill(passes_.begin(), passes_.end(), 0);
    std::fill(element_hits_.begin(), element_hits_.end(), 0);
    parent_.clear();
    object_element_.clear();
    row0_ = 0;
    col0_ = 0;
}

// Puts (x, y) in the centre element: the map's elements are aligned to whole world elements.
void GridMap::Place(double x, double y) {
    const double elem = res_ * e_;
    const int half = (n_ / e_) / 2;  // elements before the centre element
    ox_ = (std::floor(x / elem) - half) * elem;
    oy_ = (std::floor(y / elem) - half) * elem;
    placed_ = true;
}

int GridMap::Recentre(double x, double y) {
    if (!InWorld(x) || !InWorld(y)) {
        std::ostringstream os;
        os << "recentre: (" << x << ", " << y << ") must be finite and within " << kMaxCoordinate
           << " m of the origin";
        throw std::invalid_argument(os.str());
    }
    if (!placed_) {
        Place(x, y);
        return 0;
    }
    const double elem = res_ * e_;
    const int half = (n_ / e_) / 2;
    const double margin = config_.map.centre_margin;
    // The centre area: the centre element grown by the margin on every side.
    const double cx0 = ox_ + half * elem - margin;
    const double cy0 = oy_ + half * elem - margin;
    const double cx1 = cx0 + elem + 2.0 * margin;
    const double cy1 = cy0 + elem + 2.0 * margin;
    if (x >= cx0 && x < cx1 && y >= cy0 && y < cy1) return 0;
    const int dx = static_cast<int>(std::floor((x - (ox_ + half * elem)) / elem));
    const int dy = static_cast<int>(std::floor((y - (oy_ + half * elem)) / elem));
    const int elements = n_ / e_;
    if (std::abs(dx) >= elements || std::abs(dy) >= elements) {  // a jump: start afresh
        Clear();
        Place(x, y);
        return std::max(std::abs(dx), std::abs(dy));
    }
    // Scroll by dx, dy elements: the fields that wrap around are cleared (modulo arithmetic).
    for (int k = 0; k < std::abs(dx) * e_; ++k) {
        if (dx > 0) {
            ClearStorageCol(col0_);
            col0_ = (col0_ + 1) % n_;
        } else {
            col0_ = (col0_ + n_ - 1) % n_;
            ClearStorageCol(col0_);
        }
    }
    for (int k = 0; k < std::abs(dy) * e_; ++k) {
        if (dy > 0) {
            ClearStorageRow(row0_);
            row0_ = (row0_ + 1) % n_;
        } else {
            row0_ = (row0_ + n_ - 1) % n_;
            ClearStorageRow(row0_);
        }
    }
    ox_ += dx * elem;
    oy_ += dy * elem;
    return std::max(std::abs(dx), std::abs(dy));
}

std::int32_t GridMap::NewObject(std::int64_t element) {
    const auto id = static_cast<std::int32_t>(parent_.size());
    parent_.push_back(id);
    object_element_.push_back(element);
    return id;
}

std::int32_t GridMap::Find(std::int32_t a) const {
    while (parent_[static_cast<std::size_t>(a)] != a) {
        parent_[static_cast<std::size_t>(a)] =
            parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(a)])];
        a = parent_[static_cast<std::size_t>(a)];
    }
    return a;
}

std::int32_t GridMap::Root(std::int32_t object) const { return object < 0 ? -1 : Find(object); }

void GridMap::Join(std::int32_t a, std::int32_t b) {
    const std::int32_t ra = Find(a);
    const std::int32_t rb = Find(b);
    if (ra == rb) return;
    if (object_element_[static_cast<std::size_t>(ra)] !=
        object_element_[static_cast<std::size_t>(rb)]) {
        return;  // merging stays within one element
    }
    parent_[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
}

// Renumbers the objects still referenced by a field 0, 1, ... (one id per merged group) and
// drops the rest. Every frame allocates new ids and scrolling forgets old fields, so without
// this the union-find arrays would grow without bound and the int32 ids overflow on a long
// run. Ids are arbitrary; which parts belong together is unchanged.
void GridMap::CompactObjects() {
    std::vector<std::int32_t> remap(parent_.size(), -1);
    std::vector<std::int32_t> parent;
    std::vector<std::int64_t> element;
    for (Field& f : fields_) {
        for (ObjectPart& p : f.parts) {
            if (p.Empty()) continue;
            const std::int32_t root = Find(p.object);
            std::int32_t& id = remap[static_cast<std::size_t>(root)];
            if (id < 0) {
                id = static_cast<std::int32_t>(parent.size());
                parent.push_back(id);
                element.push_back(object_element_[static_cast<std::size_t>(root)]);
            }
            p.object = id;
        }
    }
    parent_.swap(parent);
    object_element_.swap(element);
}

std::size_t GridMap::Bytes() const {
    return fields_.size() * (sizeof(Field) + sizeof(float)) +
           (hits_.size() + passes_.size()) * sizeof(std::uint16_t) + element_hits_.size() +
           hit_sums_.capacity() * sizeof(std::int32_t) + parent_.capacity() * sizeof(std::int32_t) +
           object_element_.capacity() * sizeof(std::int64_t) +
           cells_.capacity() * sizeof(FrameCell) + touched_.capacity() * sizeof(std::size_t) +
           cell_of_.capacity() * sizeof(std::int32_t);
}

int GridMap::MarkCritical(double x, double y, double radius, double stamp) {
    if (!std::isfinite(x) || !std::isfinite(y) || !(radius >= 0.0)) return 0;
    if (!placed_) Recentre(x, y);
    const int reach = static_cast<int>(std::ceil(radius / res_)) + 1;
    const int col = static_cast<int>(std::floor((x - ox_) / res_));
    const int row = static_cast<int>(std::floor((y - oy_) / res_));
    int marked = 0;
    for (int r = std::max(0, row - reach); r <= std::min(n_ - 1, row + reach); ++r) {
        for (int c = std::max(0, col - reach); c <= std::min(n_ - 1, col + reach); ++c) {
            const Index idx{r, c};
            const Vec3 centre = CentreOf(idx);
            if (std::hypot(centre.x - x, centre.y - y) > radius) continue;
            Field& field = fields_[Storage(idx)];
            ObjectPart& part = field.parts[static_cast<int>(Slot::kSolid)];
            const float top = part.Empty() ? 0.0F : Top(field, part);
            const float ground = std::isfinite(field.ground.elevation) ? field.ground.elevation
                                 : part.Empty()                        ? 0.0F
                                                                       : part.z_ground;
            if (part.Empty()) part.object = NewObject(ElementOf(idx));
            part.z_ground = ground;
            part.z_bottom = ground;
            part.z_top = ground + std::max(top, static_cast<float>(config_.vehicle.height));
            part.type = Obstacle::kInsurmountable;
            part.stamp = static_cast<float>(stamp);
            part.hits = std::max<std::uint16_t>(part.hits, 1);
            part.marked = true;
            ++marked;
        }
    }
    return marked;
}

}  // namespace undergrowth::memory
