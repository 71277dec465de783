#pragma once
// Linear spring-dashpot normal contact (the paper's main model).
//   F_n = k delta - eta v_n                        [k a]
//   delta = r_i + r_j - |r_ij| > 0   overlap       [a]
//   v_n = (v_i - v_j) . n, n = r_ij/|r_ij|         [a sqrt(k/m)], negative when approaching
// Units m = k = a = 1, so the damping input eta/sqrt(k m) is eta itself.
#include <cmath>
#include <numbers>

namespace jamsweep {

class LinearSpringDashpot {
public:
    struct Params {
        double k = 1.0;   // spring constant [k]
        double eta = 1.0; // dashpot coefficient [sqrt(k m)]
    };

    LinearSpringDashpot() : m_k(1.0), m_eta(1.0) {}
    explicit LinearSpringDashpot(Params p) : m_k(p.k), m_eta(p.eta) {}

    double eta() const noexcept { return m_eta; }
    Params params() const noexcept { return {m_k, m_eta}; }
    double elasticForce(double delta, double /*rsum*/) const noexcept { return m_k * delta; }
    // E = k delta^2 / 2   [k a^2]
    double elasticEnergy(double delta, double /*rsum*/) const noexcept {
        return 0.5 * m_k * delta * delta;
    }
    // Duration of an undamped binary collision of two particles of mass 1 (reduced mass 1/2):
    // pi sqrt(m_eff/k). Damping only lengthens it, and the dashpot has its own limit
    // (maxResolvedTimeStep), so this is the time the step must resolve.
    double contactTime(double /*impact_speed*/, double /*rsum*/) const noexcept {
        const double m_eff = 0.5;
        return std::numbers::pi * std::sqrt(m_eff / m_k);
    }

private:
    double m_k;
    double m_eta;
};

} // namespace jamsweep
