// A stable LSD radix sort by a 32-bit key, for the per-column sorts of the scan analysis: a few
// hundred elements, where std::sort spends its time in mispredicted comparisons.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace undergrowth {

/// An unsigned key that orders as the float does: -0 and +0 are equal, NaN sorts beyond +inf.
inline std::uint32_t FloatOrderKey(float f) {
    if (f == 0.0F) f = 0.0F;  // -0 == +0, as std::sort sees them
    std::uint32_t u = 0;
    std::memcpy(&u, &f, sizeof u);
    return (u & 0x80000000U) != 0 ? ~u : (u | 0x80000000U);
}

/// Stable insertion sort of [first, first + n) by `less`; what small inputs need (no buffer,
/// unlike std::stable_sort). Stops, returning false with the range partly sorted (a
/// permutation that keeps equal elements in their order), once it has moved elements more
/// than `budget` places in all.
template <class T, class Less>
bool InsertionSort(T* first, std::size_t n, Less less,
                   std::size_t budget = std::numeric_limits<std::size_t>::max()) {
    std::size_t moves = 0;
    for (std::size_t i = 1; i < n; ++i) {
        if (!less(first[i], first[i - 1])) continue;
        T x = first[i];
        std::size_t j = i;
        for (; j > 0 && less(x, first[j - 1]); --j) first[j] = first[j - 1];
        first[j] = x;
        moves += i - j;
        if (moves > budget) return false;
    }
    return true;
}

/// Sorts v stably by key(element) (std::uint32_t), ascending; `tmp` is scratch space. Digits
/// that all elements share cost one histogram pass and no scatter.
template <class T, class Key>
void RadixSortBy(std::vector<T>* v, std::vector<T>* tmp, Key key) {
    const std::size_t n = v->size();
    if (n < 48) {
        InsertionSort(v->data(), n, [&key](const T& a, const T& b) { return key(a) < key(b); });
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

namespace undergrowth {

/// Sorts v by `less`, a strict weak order led by the float value(element): a radix sort by value
/// quantised over its range (one pass over about 2n quanta below 256 elements, two passes over
/// 16 bits from there), then insertion sort, which only has to order
/// elements within one quantum of each other. Falls back to std::sort when the values are not
/// finite or the fix-up would cost more than a few moves per element. The result is what
/// std::stable_sort(v, less) gives.
template <class T, class Value, class Less>
void QuantisedSortBy(std::vector<T>* v, std::vector<T>* tmp, Value value, Less less) {
    const std::size_t n = v->size();
    if (n < 2) return;
    float lo = value((*v)[0]);
    float hi = lo;
    for (const T& x : *v) {
        const float f = value(x);
        lo = f < lo ? f : lo;
        hi = f > hi ? f : hi;
    }
    const double range = static_cast<double>(hi) - lo;
    if (n < 48) {
        InsertionSort(v->data(), n, less);
        return;
    }
    if (!(range > 0.0) || !(range < 1e30)) {
        std::stable_sort(v->begin(), v->end(), less);
        return;
    }
    thread_local std::vector<std::uint16_t> key;
    key.resize(n);
    tmp->resize(n);
    if (n < 256) {
        // One stable counting pass over about 2n quanta (a map column of a ring scanner, some
        // 60 returns): the histogram's fixed cost dominates at these sizes.
        const std::size_t bins = 2 * n;  // at most 510 (n < 256); a power of two buys nothing
        const float top = static_cast<float>(bins - 1);
        const float scale = static_cast<float>(static_cast<double>(bins - 1) / range) * 0.99999F;
        std::array<std::uint32_t, 512> count;  // NOLINT: the first `bins` are cleared
        std::fill(count.begin(), count.begin() + static_cast<std::ptrdiff_t>(bins), 0U);
        for (std::size_t i = 0; i < n; ++i) {
            const float q = (value((*v)[i]) - lo) * scale;
            const auto k = static_cast<std::uint16_t>(q > 0.0F ? (q < top ? q : top) : 0.0F);
            key[i] = k;
            ++count[k];
        }
        std::uint32_t sum = 0;
        for (std::size_t b = 0; b < bins; ++b) {
            const std::uint32_t here = count[b];
            count[b] = sum;
            sum += here;
        }
        T* a = v->data();
        T* t = tmp->data();
        for (std::size_t i = 0; i < n; ++i) t[count[key[i]]++] = a[i];
        std::copy(t, t + n, a);
        if (!InsertionSort(a, n, less, 8 * n + 64)) std::stable_sort(v->begin(), v->end(), less);
        return;
    }
    // Two stable passes, low byte then high byte, each key computed once.
    const float scale = static_cast<float>(65535.0 / range) * 0.99999F;
    thread_local std::vector<std::uint16_t> key_tmp;
    key_tmp.resize(n);
    std::array<std::uint32_t, 256> low{};
    std::array<std::uint32_t, 256> high{};
    for (std::size_t i = 0; i < n; ++i) {
        const float q = (value((*v)[i]) - lo) * scale;
        const auto k = static_cast<std::uint16_t>(q > 0.0F ? (q < 65535.0F ? q : 65535.0F) : 0.0F);
        key[i] = k;
        ++low[k & 0xffU];
        ++high[k >> 8U];
    }
    auto offsets = [](std::array<std::uint32_t, 256>* c) {
        std::uint32_t sum = 0;
        for (std::uint32_t& b : *c) {
            const std::uint32_t here = b;
            b = sum;
            sum += here;
        }
    };
    offsets(&low);
    offsets(&high);
    T* a = v->data();
    T* b = tmp->data();
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t at = low[key[i] & 0xffU]++;
        b[at] = a[i];
        key_tmp[at] = key[i];
    }
    for (std::size_t i = 0; i < n; ++i) a[high[key_tmp[i] >> 8U]++] = b[i];
    // Insertion sort: stable, and linear while the elements are nearly in order.
    if (!InsertionSort(a, n, less, 8 * n + 64)) std::stable_sort(v->begin(), v->end(), less);
}

}  // namespace undergrowth
