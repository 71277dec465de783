#pragma once
// The paper's energy balance (its Eq. 7 and Fig. 4): nu (T / k a^2)^(3/2) against Sigma Gamma,
// with the exponent p of nu T^(3/2) ~ (Sigma Gamma)^p fitted near nu_c (the paper finds about
// 0.9). Alongside, the exact steady-state identity: the dashpots' dissipation rate per volume
// equals the work of the shear stress, Sigma Gamma.
#include <optional>
#include <string>
#include <vector>

#include "analysis/StatePoint.hpp"

namespace jamsweep::analysis {

struct EnergyBalancePoint {
    double nu = 0.0, gamma = 0.0;
    double work = 0.0, work_err = 0.0; // Sigma Gamma
    double haff = 0.0, haff_err = 0.0; // nu T^(3/2)
    double dissipation = 0.0, dissipation_err = 0.0;
};

struct EnergyBalance {
    std::vector<EnergyBalancePoint> points;
    std::vector<double> fit_nus; // the volume fractions the exponent is fitted on
    // Fitted on the two nearest nu_c, as the paper's Fig. 4 is; otherwise on every nu (no nu_c),
    // which is not the paper's quantity.
    bool near_nu_c = false;
    bool found = false;
    std::string problem;
    double exponent = 0.0, exponent_err = 0.0, prefactor = 0.0;
    int fit_points = 0;
    // The Gamma range of the fitted points: every Gamma at those nu, as the paper's Fig. 4 (the
    // Gamma window of nu_c and the exponents does not apply).
    double gamma_min = 0.0, gamma_max = 0.0;
    // nu T^(3/2) / (Sigma Gamma), smallest and largest over the fitted points: Eq. 7 of the paper
    // writes it as about 1, a scaling estimate whose constant the paper does not give.
    double ratio_min = 0.0, ratio_max = 0.0;
    // The largest |dissipation / (Sigma Gamma) - 1| over the points, and that deviation in units of
    // its error.
    double identity_max_deviation = 0.0, identity_max_pull = 0.0;
};

// Fits on the two volume fractions nearest nu_c when it is given (as the paper does), else on every
// point.
EnergyBalance energyBalance(const ModelTable& table, std::optional<double> nu_c);

} // namespace jamsweep::analysis
