// A stable LSD radix sort by a 32-bit key, for the per-column sorts of the scan analysis: a few
// hundred elements, where std::sort spends its time in mispredicted comparisons.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

namespace undergrowth {

/// An unsigned key that orders as the float does: -0 and +0 are equal, NaN sorts beyond +inf.
inline std::uint32_t FloatOrderKey(float f) {
    if (f == 0.0F) f = 0.0F;  // -0 == +0, as std::sort sees them
    std::uint32_t u = 0;
    std::memcpy(&u, &f, sizeof u);
    return (u & 0x80000000U) != 0 ? ~u : (u | 0x80000000U);
}

/// Sorts v stably by key(element) (std::uint32_t), ascending; `tmp` is scratch space. Digits
/// that all elements share cost one histogram pass and no scatter.
template <class T, class Key>
void RadixSortBy(std::vector<T>* v, std::vector<T>* tmp, Key key) {
    const std::size_t n = v->size();
    if (n < 48) {
        std::stable_sort(v->begin(), v->end(),
                         [&key](const T& a, const T& b) { return key(a) < key(b); });
        return;
    }
    std::array<std::array<std::uint32_t, 256>, 4> count{};
    for (const T& x : *v) {
        const std::uint32_t k = key(x);
        ++count[0][k & 0xffU];
        ++count[1][(k >> 8U) & 0xffU];
        ++count[2][(k >> 16U) & 0xffU];
        ++count[3][k >> 24U];
    }
    tmp->resize(n);
    T* src = v->data();
    T* dst = tmp->data();
    for (unsigned d = 0; d < 4; ++d) {
        std::array<std::uint32_t, 256>& c = count[d];
        const unsigned shift = 8U * d;
        if (c[(key(src[0]) >> shift) & 0xffU] == n) continue;  // every element shares it
        std::uint32_t sum = 0;
        for (std::uint32_t& b : c) {
            const std::uint32_t here = b;
            b = sum;
            sum += here;
        }
        for (std::size_t i = 0; i < n; ++i) dst[c[(key(src[i]) >> shift) & 0xffU]++] = src[i];
        std::swap(src, dst);
    }
    if (src != v->data()) std::copy(src, src + n, v->data());
}

}  // namespace undergrowth
