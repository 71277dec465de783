#pragma once
// Hertzian contact on the relative overlap (the paper's Fig. 6 model, stiffness k'):
//   F_n = k' (delta / (r_i + r_j))^{3/2} - eta v_n     [k']
//   delta = r_i + r_j - |r_ij| > 0   overlap            [a]
//   v_n = (v_i - v_j) . n, n = r_ij/|r_ij|             [sqrt(k' a / m)], negative when
//                                                        approaching
// which is the paper's k'(1 - |r_ij|/(r_i + r_j))^{3/2}.
// Units m = k' = a = 1: the damping input eta sqrt(a)/sqrt(k' m) is eta itself.
#include <cmath>

#include "engine/HertzSpringDashpot.hpp"

namespace jamsweep {

class HertzRelativeSpringDashpot {
public:
    struct Params {
        double k = 1.0;   // k' [k']
        double eta = 1.0; // [sqrt(k' m / a)]
    };

    HertzRelativeSpringDashpot() : m_k(1.0), m_eta(1.0) {}
    explicit HertzRelativeSpringDashpot(Params p) : m_k(p.k), m_eta(p.eta) {}

    double eta() const noexcept { return m_eta; }
    Params params() const noexcept { return {m_k, m_eta}; }
    double elasticForce(double delta, double rsum) const noexcept {
        const double rel = delta / rsum;
        return m_k * rel * std::sqrt(rel);
    }
    // E = (2/5) k' rsum (delta/rsum)^{5/2}   [k' a]
    double elasticEnergy(double delta, double rsum) const noexcept {
        const double rel = delta / rsum;
        return 0.4 * m_k * rsum * rel * rel * std::sqrt(rel);
    }
    // Same as Hertz with the effective stiffness k' / rsum^{3/2}.
    double contactTime(double impact_speed, double rsum) const noexcept {
        return HertzSpringDashpot::hertzContactTime(m_k / (rsum * std::sqrt(rsum)), impact_speed);
    }

private:
    double m_k;
    double m_eta;
};

} // namespace jamsweep
