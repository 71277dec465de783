#include "analysis/EnergyBalance.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/WeightedFit.hpp"

namespace jamsweep::analysis {

EnergyBalance energyBalance(const ModelTable& table, std::optional<double> nu_c) {
    EnergyBalance eb;
    for (const StatePoint& p : table.points) {
        if (!(p.sigma.value > 0.0 && p.temperature.value > 0.0)) continue;
        EnergyBalancePoint e;
        e.nu = p.nu;
        e.gamma = p.gamma;
        e.work = p.sigma.value * p.gamma;
        e.work_err = p.sigma.error * p.gamma;
        e.haff = p.nu * std::pow(p.temperature.value, 1.5);
        e.haff_err = 1.5 * p.nu * std::sqrt(p.temperature.value) * p.temperature.error;
        e.dissipation = p.dissipation.value;
        e.dissipation_err = p.dissipation.error;
        const double dev = e.dissipation / e.work - 1.0;
        const double dev_err =
            std::hypot(e.dissipation_err / e.work, e.dissipation * e.work_err / (e.work * e.work));
        if (std::abs(dev) > std::abs(eb.identity_max_deviation)) eb.identity_max_deviation = dev;
        if (dev_err > 0.0)
            eb.identity_max_pull = std::max(eb.identity_max_pull, std::abs(dev) / dev_err);
        eb.points.push_back(e);
    }
    std::vector<double> nus = table.nus();
    if (nu_c && nus.size() > 2) {
        std::sort(nus.begin(), nus.end(),
                  [&](double a, double b) { return std::abs(a - *nu_c) < std::abs(b - *nu_c); });
        nus.resize(2);
        std::sort(nus.begin(), nus.end());
    }
    eb.near_nu_c = nu_c.has_value();
    eb.fit_nus = nus;
    std::vector<double> x, y, sx, sy;
    for (const EnergyBalancePoint& e : eb.points) {
        if (std::none_of(nus.begin(), nus.end(), [&](double v) { return sameGridValue(v, e.nu); }))
            continue;
        if (!(std::isfinite(e.work_err) && e.work_err > 0.0 && std::isfinite(e.haff_err) &&
              e.haff_err > 0.0))
            continue;
        const double ratio = e.haff / e.work;
        eb.gamma_min = x.empty() ? e.gamma : std::min(eb.gamma_min, e.gamma);
        eb.gamma_max = x.empty() ? e.gamma : std::max(eb.gamma_max, e.gamma);
        eb.ratio_min = x.empty() ? ratio : std::min(eb.ratio_min, ratio);
        eb.ratio_max = x.empty() ? ratio : std::max(eb.ratio_max, ratio);
        x.push_back(std::log(e.work));
        y.push_back(std::log(e.haff));
        sx.push_back(e.work_err / e.work);
        sy.push_back(e.haff_err / e.haff);
    }
    eb.fit_points = static_cast<int>(x.size());
    if (x.size() < 3) {
        eb.problem = "fewer than 3 points to fit the energy balance on";
        return eb;
    }
    // Errors on both axes: the effective variance sy^2 + p^2 sx^2, iterated on p.
    double p = 1.0;
    LineFit l;
    for (int it = 0; it < 5; ++it) {
        std::vector<double> s(x.size());
        for (std::size_t i = 0; i < x.size(); ++i)
            s[i] = std::hypot(sy[i], p * sx[i]);
        l = fitLine(x, y, s);
        p = l.slope;
    }
    eb.found = true;
    eb.exponent = l.slope;
    eb.exponent_err = l.slope_err;
    eb.prefactor = std::exp(l.intercept);
    return eb;
}

} // namespace jamsweep::analysis
