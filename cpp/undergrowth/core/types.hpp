// Enumerations and small value types shared by every stage of undergrowth.
//
// The numeric values of PointClass and Obstacle are part of the public contract (DESIGN.md):
// label files, evaluation and users rely on them. Never renumber; only append.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace undergrowth {

/// Class of a point relative to the load-bearing surface (paper Sec. V-A, Fig. 3).
enum class PointClass : std::uint8_t {
    kUnknown = 0,        ///< Not judged: non-finite, out of range, self hit, or no surface nearby.
    kGround = 1,         ///< Within the ground band of the load-bearing surface.
    kBeneathGround = 2,  ///< Below the surface by more than the band: candidate negative obstacle.
    kNearGround = 3,     ///< Above the band, up to the ground clearance: traversable slowly.
    kFarGround = 4,      ///< Above the clearance, up to the vehicle height: may be insurmountable.
    kSky = 5,            ///< Above the vehicle height: the robot passes beneath.
};

/// Obstacle verdict of a point (paper Sec. V-B to V-D).
enum class Obstacle : std::uint8_t {
    kNone = 0,              ///< No obstacle (ground, sky, or unknown).
    kVegetation = 1,        ///< Flexible vegetation: drivable at reduced speed.
    kTactile = 2,           ///< Solid with ground contact only: the bumper may test it.
    kInsurmountable = 3,    ///< Contact with ground and sky, e.g. a tree trunk. Critical.
    kOverhanging = 4,       ///< No ground contact, below robot height. Critical (sensor phalanx).
    kHarmlessOverhang = 5,  ///< Entirely above the robot.
    kNegative = 6,          ///< Ditch, hole or drop. Critical.
    kStep = 7,              ///< Positive step beyond the climbing capability. Critical.
};

namespace detail {
/// The critical types, the rule itself: INSURMOUNTABLE, OVERHANGING, NEGATIVE and STEP.
constexpr bool IsCriticalRule(Obstacle o) {
    return o == Obstacle::kInsurmountable || o == Obstacle::kOverhanging ||
           o == Obstacle::kNegative || o == Obstacle::kStep;
}
/// The rule for every byte value, tabled at compile time: the per-point loops ask it of every
/// point, and one load is cheaper than the four comparisons (about nine instructions).
inline constexpr std::array<bool, 256> kCritical = [] {
    std::array<bool, 256> table{};
    for (std::size_t v = 0; v < table.size(); ++v) {
        table[v] = IsCriticalRule(static_cast<Obstacle>(v));
    }
    return table;
}();
}  // namespace detail

/// True for the obstacle types that must be evaded in any case (DESIGN.md `critical`).
constexpr bool IsCritical(Obstacle o) { return detail::kCritical[static_cast<std::uint8_t>(o)]; }

/// How much an obstacle type restricts the robot, for picking the worst of several:
/// none < harmless overhang < vegetation < tactile < the critical types.
constexpr int Severity(Obstacle o) {
    switch (o) {
        case Obstacle::kNone:
            return 0;
        case Obstacle::kHarmlessOverhang:
            return 1;
        case Obstacle::kVegetation:
            return 2;
        case Obstacle::kTactile:
            return 3;
        case Obstacle::kStep:
            return 4;
        case Obstacle::kNegative:
            return 5;
        case Obstacle::kOverhanging:
            return 6;
        case Obstacle::kInsurmountable:
            return 7;
    }
    return 0;
}

/// A point in the in-plane coordinates of one column: s [m] signed horizontal distance from the
/// sensor's foot along the column direction, z [m] height in the gravity-aligned vehicle frame.
struct PlanePoint {
    float s = 0.0F;
    float z = 0.0F;
};

}  // namespace undergrowth
