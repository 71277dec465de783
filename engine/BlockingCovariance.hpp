#pragma once
// The correlation of the errors of two means measured on the same samples (Sigma and Pi of one
// run), by blocking both series together. Two BlockingAccumulators pair their samples into the
// same blocks at every level, so this class keeps only what they lack: the co-moment
//   C_k = sum over level-k blocks of (x_b - mean_x)(y_b - mean_y)
// of each level, updated with Welford's rule in step with them. The correlation of the two means
// is that of their block means at the coarser of the two levels the accumulators take their
// errors from (blocks longer than both correlation times): rho = C_k / sqrt(M2x_k M2y_k).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/SteadyStateStats.hpp"

namespace jamsweep {

class BlockingCovariance {
public:
    // Adds the sample (x, y) to a, b and the co-moments. a and b must hold the same samples, all
    // of them added through this call since they were empty (or restored with this object).
    void add(BlockingAccumulator& a, BlockingAccumulator& b, const double x0, const double y0) {
        double x = x0, y = y0;
        const auto& la = a.levels();
        const auto& lb = b.levels();
        // Walk the levels as a.add() and b.add() will, reading their state before the update.
        for (std::size_t k = 0;; ++k) {
            if (k == m_comoment.size()) m_comoment.push_back(0.0);
            if (k >= la.size()) break; // a new level: one block, no co-moment yet
            const auto& lx = la[k];
            const auto& ly = lb[k];
            const double count = static_cast<double>(lx.count + 1);
            const double dx = x - lx.mean;
            const double mean_y = ly.mean + (y - ly.mean) / count;
            m_comoment[k] += dx * (y - mean_y);
            if (!lx.has_pending) break;
            x = 0.5 * (lx.pending + x);
            y = 0.5 * (ly.pending + y);
        }
        a.add(x0);
        b.add(y0);
    }

    // The correlation coefficient of the errors of the two means; NaN with fewer than
    // kMinBlocks blocks at the level (with a handful it says little: with two it is +-1), or when
    // either series is constant.
    double correlation(const BlockingAccumulator& a, const BlockingAccumulator& b) const {
        const auto ka = a.errorLevel(), kb = b.errorLevel();
        constexpr double nan = std::numeric_limits<double>::quiet_NaN();
        if (!ka || !kb) return nan;
        const std::size_t k = std::max(*ka, *kb);
        if (k >= m_comoment.size() || k >= a.levels().size() || k >= b.levels().size()) return nan;
        const double vx = a.levels()[k].m2, vy = b.levels()[k].m2;
        if (!(vx > 0.0 && vy > 0.0) || a.levels()[k].count < BlockingAccumulator::kMinBlocks)
            return nan;
        return std::clamp(m_comoment[k] / std::sqrt(vx * vy), -1.0, 1.0);
    }

    const std::vector<double>& comoments() const noexcept { return m_comoment; }
    void restore(std::vector<double> comoments) { m_comoment = std::move(comoments); }

private:
    std::vector<double> m_comoment;
};

// The correlation of a finished run recomputed from its production samples of Sigma and Pi (for a
// run continued from a checkpoint that lacked the co-moments): the samples go through fresh
// accumulators, and the result counts only if those end bitwise equal to the run's own (then it
// is exactly what the run would have computed).
struct ReplayedCorrelation {
    bool matches = false; // the replay reproduced the run's accumulators
    double rho = std::numeric_limits<double>::quiet_NaN(); // NaN also when the run has none
};

inline ReplayedCorrelation
replayedCorrelation(const std::vector<double>& sigma, const std::vector<double>& pi,
                    const std::vector<BlockingAccumulator::Level>& sigma_levels,
                    const std::vector<BlockingAccumulator::Level>& pi_levels) {
    if (sigma.size() != pi.size()) return {};
    BlockingAccumulator a, b;
    BlockingCovariance cov;
    for (std::size_t i = 0; i < sigma.size(); ++i)
        cov.add(a, b, sigma[i], pi[i]);
    const auto same = [](const std::vector<BlockingAccumulator::Level>& x,
                         const std::vector<BlockingAccumulator::Level>& y) {
        if (x.size() != y.size()) return false;
        for (std::size_t k = 0; k < x.size(); ++k)
            if (x[k].count != y[k].count || x[k].mean != y[k].mean || x[k].m2 != y[k].m2 ||
                x[k].has_pending != y[k].has_pending || x[k].pending != y[k].pending)
                return false;
        return true;
    };
    if (!same(a.levels(), sigma_levels) || !same(b.levels(), pi_levels)) return {};
    return {true, cov.correlation(a, b)};
}

} // namespace jamsweep
