#pragma once
// Steady-state mean and standard error of a correlated time series by online blocking
// (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)): the series is averaged pairwise into
// blocks of 2^k samples, level by level, in O(log n) memory. The block size is chosen with the
// criterion of Lee et al., Phys. Rev. E 83, 066706 (2011): the smallest level k with
// (2^k)^3 > 2 n (se_k / se_0)^4.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace jamsweep {

struct Estimate {
    double mean = std::numeric_limits<double>::quiet_NaN();
    double error = std::numeric_limits<double>::quiet_NaN(); // standard error of the mean
    double effective_samples = 0.0;                          // variance / error^2
    std::uint64_t samples = 0;
    bool converged = false; // false: too few blocks for the chosen block size; error is a bound
};

class BlockingAccumulator {
public:
    struct Level {
        std::uint64_t count = 0;
        double mean = 0.0; // Welford running mean and sum of squared deviations of block means
        double m2 = 0.0;
        bool has_pending = false;
        double pending = 0.0;
    };

    // The fewest blocks a level needs for its standard error to be used.
    static constexpr std::uint64_t kMinBlocks = 16;

    void add(double value) {
        for (std::size_t k = 0;; ++k) {
            if (k == m_levels.size()) m_levels.emplace_back();
            Level& level = m_levels[k];
            ++level.count;
            const double d = value - level.mean;
            level.mean += d / static_cast<double>(level.count);
            level.m2 += d * (value - level.mean);
            if (!level.has_pending) {
                level.has_pending = true;
                level.pending = value;
                return;
            }
            level.has_pending = false;
            value = 0.5 * (level.pending + value);
        }
    }

    Estimate estimate() const {
        Estimate e;
        if (m_levels.empty() || m_levels[0].count < 2) {
            if (!m_levels.empty()) e.mean = m_levels[0].mean, e.samples = m_levels[0].count;
            return e;
        }
        const Level& base = m_levels[0];
        e.mean = base.mean;
        e.samples = base.count;
        const double n = static_cast<double>(base.count);
        const double var0 = base.m2 / (n - 1.0);
        const Choice c = choose();
        e.error = c.error;
        e.converged = c.converged;
        e.effective_samples = e.error > 0.0 ? var0 / (e.error * e.error) : n;
        return e;
    }

    // The level whose standard error estimate() returns: the plateau level, or where the bound was
    // taken. None with fewer than two samples.
    std::optional<std::size_t> errorLevel() const {
        if (m_levels.empty() || m_levels[0].count < 2) return std::nullopt;
        return choose().level;
    }

    const std::vector<Level>& levels() const noexcept { return m_levels; }
    void restore(std::vector<Level> levels) { m_levels = std::move(levels); }

private:
    struct Choice {
        std::size_t level = 0;
        double error = 0.0;
        bool converged = false;
    };

    // Needs at least two samples.
    Choice choose() const {
        const Level& base = m_levels[0];
        const double n = static_cast<double>(base.count);
        const double var0 = base.m2 / (n - 1.0);
        const double se0 = std::sqrt(var0 / n);
        Choice bound{0, se0, false};
        for (std::size_t k = 0; k < m_levels.size() && m_levels[k].count >= kMinBlocks; ++k) {
            const double se = standardError(m_levels[k]);
            if (se > bound.error) bound = {k, se, false};
            const double ratio = se0 > 0.0 ? se / se0 : 1.0;
            if (std::pow(2.0, 3.0 * static_cast<double>(k)) > 2.0 * n * std::pow(ratio, 4))
                return {k, se, true};
        }
        return bound;
    }

    static double standardError(const Level& level) {
        const double m = static_cast<double>(level.count);
        return std::sqrt(level.m2 / (m - 1.0) / m);
    }
    std::vector<Level> m_levels;
};

} // namespace jamsweep
