#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "undergrowth/core/fast_math.hpp"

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

}  // namespace
}  // namespace undergrowth
