// Reading fuzzer bytes as typed values: every Take succeeds (zeros once the bytes run out), so
// any input is a valid program for the harness.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace undergrowth::fuzz {

class Input {
public:
    Input(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

    template <class T>
    T Take() {
        T v{};
        if (n_ >= sizeof(T)) {
            std::memcpy(&v, p_, sizeof(T));
            p_ += sizeof(T);
            n_ -= sizeof(T);
        } else {
            n_ = 0;
        }
        return v;
    }
    /// A coordinate [m]: int16 / scale mostly (±32 m at scale 1000), the raw float bits when
    /// `raw` (NaN, inf, 1e38, denormals).
    double Coordinate(bool raw, double scale = 1000.0) {
        if (raw) return static_cast<double>(Take<float>());
        return Take<std::int16_t>() / scale;
    }
    std::size_t Left() const { return n_; }

private:
    const std::uint8_t* p_;
    std::size_t n_;
};

/// Aborts (a finding) when an invariant of the output does not hold.
inline void Require(bool ok) {
    if (!ok) std::abort();
}

}  // namespace undergrowth::fuzz
