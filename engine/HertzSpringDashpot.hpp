#pragma once
// Hertzian normal contact with a constant dashpot (the paper's Figs 7-8, stiffness k'').
//   F_n = k'' delta^{3/2} - eta v_n                [k'' a^{3/2}]
//   delta = r_i + r_j - |r_ij| > 0   overlap       [a]
//   v_n = (v_i - v_j) . n, n = r_ij/|r_ij|         [a sqrt(k'' sqrt(a) / m)], negative
//                                                   when approaching
// Units m = k'' = a = 1: the damping input eta/sqrt(k'' m sqrt(a)) is eta itself, and shear rate
// and stresses are the paper's Gamma' = gamma sqrt(m/(k'' sqrt a)), Sigma' = sigma sqrt(a)/k''.
#include <cmath>

namespace jamsweep {

class HertzSpringDashpot {
public:
    struct Params {
        double k = 1.0;   // k'' [k'']
        double eta = 1.0; // [sqrt(k'' m sqrt(a))]
    };

    HertzSpringDashpot() : m_k(1.0), m_eta(1.0) {}
    explicit HertzSpringDashpot(Params p) : m_k(p.k), m_eta(p.eta) {}

    double eta() const noexcept { return m_eta; }
    Params params() const noexcept { return {m_k, m_eta}; }
    double elasticForce(double delta, double /*rsum*/) const noexcept {
        return m_k * delta * std::sqrt(delta);
    }
    // E = (2/5) k'' delta^{5/2}   [k'' a^{5/2}]
    double elasticEnergy(double delta, double /*rsum*/) const noexcept {
        return 0.4 * m_k * delta * delta * std::sqrt(delta);
    }
    // Undamped Hertz collision time of two unit masses at impact speed v (reduced mass 1/2):
    // t_c = 2 (delta_max / v) * (2/5) B(2/5, 1/2), delta_max = (5 m_eff v^2 / (4 k))^{2/5}.
    double contactTime(double impact_speed, double /*rsum*/) const noexcept {
        return hertzContactTime(m_k, impact_speed);
    }

    static double hertzContactTime(double k, double v) noexcept {
        const double m_eff = 0.5;
        const double delta_max = std::pow(5.0 * m_eff * v * v / (4.0 * k), 0.4);
        const double beta = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
        return 2.0 * delta_max / v * 0.4 * beta;
    }

private:
    double m_k;
    double m_eta;
};

} // namespace jamsweep
