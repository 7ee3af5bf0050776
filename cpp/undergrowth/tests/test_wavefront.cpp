// The planner's wavefront (plan/wavefront.hpp) on grids with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "undergrowth/plan/wavefront.hpp"

namespace undergrowth::testing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Wavefront, OpenGridGivesTheChamferDistanceFromTheSource) {
    const std::size_t rows = 7;
    const std::size_t cols = 9;
    std::vector<double> d(rows * cols, kInf);
    std::vector<double> cost(rows * cols, 1.0);
    d[3 * cols + 4] = 0.0;
    ASSERT_EQ(plan::RelaxWavefront(d.data(), cost.data(), rows, cols), "");
    for (std::size_t r = 0; r < rows; ++r) {
        for (std::size_t c = 0; c < cols; ++c) {
            const double dr = std::abs(static_cast<double>(r) - 3.0);
            const double dc = std::abs(static_cast<double>(c) - 4.0);
            const double diag = std::min(dr, dc);
            EXPECT_NEAR(d[r * cols + c], diag * std::sqrt(2.0) + (std::max(dr, dc) - diag), 1e-12)
                << r << ", " << c;
        }
    }
}

TEST(Wavefront, AWallIsGoneRoundAndCostIsPaidOnEntering) {
    // 5 x 5, a wall in column 2 from row 0 to row 3: from (0, 0) to (0, 4) round its end.
    const std::size_t n = 5;
    std::vector<double> d(n * n, kInf);
    std::vector<double> cost(n * n, 2.0);  // 2 per cell step
    for (std::size_t r = 0; r < 4; ++r) cost[r * n + 2] = kInf;
    d[0] = 0.0;
    ASSERT_EQ(plan::RelaxWavefront(d.data(), cost.data(), n, n), "");
    for (std::size_t r = 0; r < 4; ++r) EXPECT_EQ(d[r * n + 2], kInf);  // never entered
    // To (4, 2) below the wall's end: 4 rows and 2 columns, two of the steps diagonal; the
    // same again up the far side to (0, 4).
    const double below = 2.0 * (2.0 + 2.0 * std::sqrt(2.0));
    EXPECT_NEAR(d[4 * n + 2], below, 1e-12);
    EXPECT_NEAR(d[4], 2.0 * below, 1e-12);
    EXPECT_NEAR(d[1], 2.0, 1e-12);  // next to the source, in front of the wall
}

TEST(Wavefront, SourcesKeepTheirOwnStartCostAndUnreachableCellsStayInfinite) {
    std::vector<double> d = {0.0, kInf, kInf, kInf, kInf, 0.5};
    std::vector<double> cost = {1.0, 1.0, kInf, kInf, 1.0, 1.0};  // 1 row: cut in two
    ASSERT_EQ(plan::RelaxWavefront(d.data(), cost.data(), 1, 6), "");
    EXPECT_EQ(d[0], 0.0);
    EXPECT_EQ(d[1], 1.0);
    EXPECT_EQ(d[2], kInf);
    EXPECT_EQ(d[3], kInf);
    EXPECT_EQ(d[4], 1.5);
    EXPECT_EQ(d[5], 0.5);
}

TEST(Wavefront, ALimitStopsTheWavefrontWithTheCellsBelowItExact) {
    std::vector<double> d(1 * 10, kInf);
    std::vector<double> cost(10, 1.0);
    d[0] = 0.0;
    ASSERT_EQ(plan::RelaxWavefront(d.data(), cost.data(), 1, 10, 3.5), "");
    for (int k = 0; k <= 3; ++k) EXPECT_EQ(d[k], k);    // below the limit: exact
    for (int k = 4; k < 10; ++k) EXPECT_GE(d[k], 3.5);  // beyond: at least the limit
    EXPECT_EQ(d[9], kInf);                              // never reached
}

TEST(Wavefront, BadInputIsNamedAndLeavesDUnchanged) {
    std::vector<double> d = {0.0, kInf, kInf, kInf};
    std::vector<double> cost = {1.0, 1.0, std::nan(""), 1.0};
    const std::vector<double> before = d;
    EXPECT_NE(plan::RelaxWavefront(d.data(), cost.data(), 2, 2).find("row 1, column 0"),
              std::string::npos);
    EXPECT_EQ(d, before);
    cost[2] = -0.5;
    EXPECT_NE(plan::RelaxWavefront(d.data(), cost.data(), 2, 2).find("cost: must be >= 0"),
              std::string::npos);
    cost[2] = 1.0;
    d[3] = -kInf;
    EXPECT_NE(plan::RelaxWavefront(d.data(), cost.data(), 2, 2).find("d: must be"),
              std::string::npos);
    d[3] = kInf;
    EXPECT_NE(plan::RelaxWavefront(d.data(), cost.data(), 2, 2, std::nan("")).find("limit"),
              std::string::npos);
    EXPECT_EQ(plan::RelaxWavefront(nullptr, nullptr, 0, 0), "");  // an empty grid
}

}  // namespace
}  // namespace undergrowth::testing
