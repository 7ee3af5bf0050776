#include "undergrowth/plan/wavefront.hpp"

#include <cmath>
#include <functional>
#include <queue>
#include <sstream>
#include <utility>
#include <vector>

namespace undergrowth::plan {

std::string RelaxWavefront(double* d, const double* cost, std::size_t rows, std::size_t cols,
                           double limit) {
    if (std::isnan(limit)) return "limit: must be a number or +inf, got nan";
    const std::size_t n = rows * cols;
    for (std::size_t k = 0; k < n; ++k) {
        if (std::isnan(cost[k]) || cost[k] < 0.0) {
            std::ostringstream os;
            os << "cost: must be >= 0 or inf, got " << cost[k] << " at row " << k / cols
               << ", column " << k % cols;
            return os.str();
        }
        if (std::isnan(d[k]) || d[k] == -HUGE_VAL) {
            std::ostringstream os;
            os << "d: must be a number or +inf, got " << d[k] << " at row " << k / cols
               << ", column " << k % cols;
            return os.str();
        }
    }
    // The same products the sweeps form: step * cost[u], the step's length first.
    const double kDiagonal = std::sqrt(2.0);
    using Entry = std::pair<double, std::size_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    for (std::size_t k = 0; k < n; ++k) {
        if (std::isfinite(d[k])) open.emplace(d[k], k);
    }
    const auto r_max = static_cast<std::ptrdiff_t>(rows);
    const auto c_max = static_cast<std::ptrdiff_t>(cols);
    while (!open.empty()) {
        const auto [dv, v] = open.top();
        open.pop();
        if (dv > d[v]) continue;  // stale: v was reached cheaper since
        // Every cell below the limit is final: what is left in the queue costs at least dv.
        if (dv >= limit) break;
        const auto r = static_cast<std::ptrdiff_t>(v / cols);
        const auto c = static_cast<std::ptrdiff_t>(v % cols);
        for (std::ptrdiff_t dr = -1; dr <= 1; ++dr) {
            const std::ptrdiff_t q = r + dr;
            if (q < 0 || q >= r_max) continue;
            for (std::ptrdiff_t dc = -1; dc <= 1; ++dc) {
                const std::ptrdiff_t p = c + dc;
                if ((dr == 0 && dc == 0) || p < 0 || p >= c_max) continue;
                const auto u = static_cast<std::size_t>(q * c_max + p);
                const double step = dr != 0 && dc != 0 ? kDiagonal : 1.0;
                const double du = dv + step * cost[u];
                if (du < d[u]) {
                    d[u] = du;
                    open.emplace(du, u);
                }
            }
        }
    }
    return {};
}

}  // namespace undergrowth::plan
