#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "undergrowth/core/fast_math.hpp"
#include "undergrowth/core/radix_sort.hpp"

namespace undergrowth {
namespace {

TEST(FastMath, Atan2MatchesTheLibraryEverywhere) {
    double worst = 0.0;
    for (int i = 0; i < 3600; ++i) {
        const double a = -3.14159265358979 + i * (2.0 * 3.14159265358979 / 3600.0) + 1e-4;
        for (double r : {1e-3, 1.0, 37.0, 1e4}) {
            const float x = static_cast<float>(r * std::cos(a));
            const float y = static_cast<float>(r * std::sin(a));
            worst =
                std::max(worst, static_cast<double>(std::abs(FastAtan2(y, x) - std::atan2(y, x))));
        }
    }
    EXPECT_LT(worst, 5e-6);
}

TEST(FastMath, Atan2EdgeCases) {
    EXPECT_EQ(FastAtan2(0.0F, 0.0F), 0.0F);
    EXPECT_FLOAT_EQ(FastAtan2(1.0F, 0.0F), 1.5707963F);
    EXPECT_FLOAT_EQ(FastAtan2(-1.0F, 0.0F), -1.5707963F);
    EXPECT_NEAR(FastAtan2(0.0F, -1.0F), 3.1415927F, 1e-6F);
    EXPECT_TRUE(std::isnan(FastAtan2(std::nanf(""), 1.0F)));
    EXPECT_TRUE(std::isnan(FastAtan2(1.0F, std::nanf(""))));
}

// The radix sort is stable and orders as std::stable_sort by the float: negatives, -0 == +0,
// ties in input order, lengths on both sides of the small-input cut-over.
TEST(RadixSort, EqualsStableSortByTheFloat) {
    std::mt19937 rng(3);
    for (int trial = 0; trial < 200; ++trial) {
        const std::size_t n = static_cast<std::size_t>(rng() % 600);
        std::vector<std::pair<float, int>> v(n);
        std::uniform_int_distribution<int> pick(0, 5);
        std::normal_distribution<float> g(0.0F, 30.0F);
        for (std::size_t i = 0; i < n; ++i) {
            const int kind = pick(rng);
            const float x = kind == 0 ? 0.0F : kind == 1 ? -0.0F : kind == 2 ? 1.5F : g(rng);
            v[i] = {x, static_cast<int>(i)};
        }
        std::vector<std::pair<float, int>> want = v;
        std::stable_sort(want.begin(), want.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        std::vector<std::pair<float, int>> scratch;
        RadixSortBy(&v, &scratch, [](const auto& a) { return FloatOrderKey(a.first); });
        ASSERT_EQ(v.size(), want.size());
        for (std::size_t i = 0; i < n; ++i) {
            ASSERT_EQ(v[i].second, want[i].second) << "trial " << trial << " at " << i;
        }
    }
}

// The quantised sort gives std::stable_sort's order for a comparator led by the value: clumps
// within one quantum, long runs of equal values, a far outlier that squeezes the rest into a
// few quanta (the fix-up's fallback), lengths on both sides of the cut-over.
TEST(RadixSort, QuantisedSortEqualsStableSort) {
    struct Item {
        float s;
        float z;
        int index;
    };
    auto less = [](const Item& a, const Item& b) {
        if (a.s != b.s) return a.s < b.s;
        return a.z < b.z;  // ties in s and z keep input order
    };
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.0F, 1.0F);
    for (int trial = 0; trial < 300; ++trial) {
        const std::size_t n = static_cast<std::size_t>(rng() % 700);
        std::vector<Item> v(n);
        const int kind = trial % 4;
        for (std::size_t i = 0; i < n; ++i) {
            float s = 80.0F * u(rng);
            if (kind == 1) s = 10.0F + 1e-4F * static_cast<float>(rng() % 5);  // clumps
            if (kind == 2) s = i == 0 ? 1e6F : u(rng);                         // an outlier
            if (kind == 3) s = static_cast<float>(rng() % 3) - 1.0F;           // runs
            v[i] = {s, static_cast<float>(rng() % 4), static_cast<int>(i)};
        }
        std::vector<Item> want = v;
        std::stable_sort(want.begin(), want.end(), less);
        std::vector<Item> scratch;
        QuantisedSortBy(&v, &scratch, [](const Item& a) { return a.s; }, less);
        for (std::size_t i = 0; i < n; ++i) {
            ASSERT_EQ(v[i].index, want[i].index) << "trial " << trial << " at " << i;
        }
    }
}

TEST(RadixSort, KeysOrderAsTheFloats) {
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> ascending = {-inf, -1e30F, -2.0F, -1e-30F, 0.0F, 1e-30F, 3.0F, inf};
    for (std::size_t i = 1; i < ascending.size(); ++i) {
        EXPECT_LT(FloatOrderKey(ascending[i - 1]), FloatOrderKey(ascending[i]));
    }
    EXPECT_EQ(FloatOrderKey(-0.0F), FloatOrderKey(0.0F));
}

}  // namespace
}  // namespace undergrowth
