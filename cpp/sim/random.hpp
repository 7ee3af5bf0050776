// Counter-based random numbers: every draw is a pure function of (seed, scan key, ray, stream),
// so a scan does not depend on the order in which rays are cast or on threads.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace undergrowth::sim {

/// SplitMix64's finaliser: a bijective 64-bit mix with good avalanche.
constexpr std::uint64_t Mix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ULL;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
    return x ^ (x >> 31);
}

/// A key for all draws of one ray of one scan.
constexpr std::uint64_t RayKey(std::uint64_t scan_key, std::uint64_t ray) {
    return Mix64(scan_key ^ Mix64(ray));
}

/// A key for all draws of one scan: the world's seed and the scan's time [s].
inline std::uint64_t ScanKey(std::uint64_t seed, double t) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &t, sizeof bits);
    return Mix64(Mix64(seed) ^ bits);
}

/// A uniform number in (0, 1] for stream `stream` of the ray with key `ray_key`.
inline double Uniform(std::uint64_t ray_key, std::uint64_t stream) {
    const std::uint64_t bits = Mix64(ray_key ^ Mix64(stream ^ 0xD1B54A32D192ED03ULL));
    return (static_cast<double>(bits >> 11) + 1.0) * 0x1.0p-53;
}

/// An Exp(1) draw: the optical depth a beam travels before it stops (Beer-Lambert).
inline double ExponentialDraw(std::uint64_t ray_key, std::uint64_t stream) {
    return -std::log(Uniform(ray_key, stream));
}

/// A standard normal draw (Box-Muller from two streams).
inline double NormalDraw(std::uint64_t ray_key, std::uint64_t stream) {
    const double u1 = Uniform(ray_key, 2 * stream);
    const double u2 = Uniform(ray_key, 2 * stream + 1);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

/// Streams of one ray. Object i of the world uses stream kStreamObjects + i.
enum Stream : std::uint64_t {
    kStreamGrass = 1,    ///< the terrain's grass layer
    kStreamSurface = 2,  ///< whether a surface returns the beam (water: specular)
    kStreamDropout = 3,  ///< sensor dropout
    kStreamNoise = 4,    ///< Gaussian range noise (uses streams 8 and 9)
    kStreamObjects = 16,
};

}  // namespace undergrowth::sim
