#include "engine/SimulationConfig.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/Packing.hpp"

namespace jamsweep {

namespace {

std::string fmt(double v) {
    std::ostringstream os;
    os.precision(6);
    os << v;
    return os.str();
}

void require(bool ok, const std::string& message) {
    if (!ok) throwInvalid(message);
}

} // namespace

double defaultTimeStep(ContactLawKind law) {
    switch (law) {
    case ContactLawKind::Linear:
        return 0.05;
    case ContactLawKind::Hertz:
        return 0.05;
    case ContactLawKind::HertzRelative:
        return 0.05;
    }
    return 0.05;
}

namespace {

// The explicit dashpot relaxes a relative velocity at the rate eta/m_eff per contact, several
// contacts at once in a packing; an explicit step is stable only well below m_eff/eta. At
// eta = 10, runs at nu = 0.66 blow up at dt = 0.02 (dt eta/m_eff = 0.4) and are stable at
// dt = 0.015; the limit 0.2 m_eff/eta (0.01 there, 0.1 at eta = 1) keeps a factor 1.5.
// Infinite without damping.
double dashpotStableTimeStep(double eta) {
    const double m_eff = 0.5;
    return eta > 0.0 ? 0.2 * m_eff / eta : std::numeric_limits<double>::infinity();
}

} // namespace

double maxResolvedTimeStep(const SimulationConfig& c) {
    // Contacts between the smallest particles are the stiffest (hertz-relative) and the impact
    // speed that matters is about 1 a sqrt(k/m) or the shear velocity across a particle.
    const double impact_speed = std::max(1.0, 2.0 * c.shear_rate);
    const double rsum_min = 0.7;
    const ContactLaw law = makeContactLaw(c.law, c.eta);
    const double tc =
        std::visit([&](const auto& l) { return l.contactTime(impact_speed, rsum_min); }, law);
    return std::min(tc / 10.0, dashpotStableTimeStep(c.eta));
}

double effectiveTimeStep(const SimulationConfig& c) {
    return c.dt ? *c.dt : defaultTimeStep(c.law);
}

void validate(const SimulationConfig& c) {
    require(c.n > 0 && c.n % 4 == 0 && c.n <= kMaxParticles,
            "n must be a positive multiple of 4 (at most 10^7), got " + std::to_string(c.n));
    require(std::isfinite(c.nu) && c.nu > 0.0 && c.nu <= kMaxVolumeFraction,
            "nu must be in (0, " + fmt(kMaxVolumeFraction) + "], got " + fmt(c.nu));
    require(std::isfinite(c.shear_rate) && c.shear_rate > 0.0,
            "gamma must be > 0, got " + fmt(c.shear_rate));
    require(std::isfinite(c.eta) && c.eta >= 0.0, "eta must be >= 0, got " + fmt(c.eta));
    if (c.dt) require(std::isfinite(*c.dt) && *c.dt > 0.0, "dt must be > 0, got " + fmt(*c.dt));
    const double dt = effectiveTimeStep(c);
    const double dt_max = maxResolvedTimeStep(c);
    // Say which limit binds: the contact time, or the dashpot's stability.
    const bool dashpot = dt_max == dashpotStableTimeStep(c.eta);
    require(dt <= dt_max, "dt = " + fmt(dt) +
                              (dashpot ? " is above the dashpot's stability limit (law "
                                       : " does not resolve a contact (law ") +
                              std::string(lawName(c.law)) + " with eta = " + fmt(c.eta) +
                              " needs dt <= " + fmt(dt_max) +
                              (dashpot ? ", 0.1 / eta)" : ", a tenth of the contact time)"));
    require(std::isfinite(c.equilibrate_strain) && c.equilibrate_strain >= 0.0,
            "equil-strain must be >= 0, got " + fmt(c.equilibrate_strain));
    require(std::isfinite(c.production_strain) && c.production_strain > 0.0,
            "prod-strain must be > 0, got " + fmt(c.production_strain));
    if (c.ensemble == Ensemble::ConstantPressure) {
        require(std::isfinite(c.pi_target) && c.pi_target > 0.0,
                "pi must be > 0, got " + fmt(c.pi_target));
        require(std::isfinite(c.barostat_strain) && c.barostat_strain > 0.0,
                "barostat-strain must be > 0, got " + fmt(c.barostat_strain));
    }
    require(std::isfinite(c.skin) && c.skin > 0.0 && c.skin <= 1.0,
            "skin must be in (0, 1], got " + fmt(c.skin));
    const double side = cubeSide(c.n, c.nu);
    require(side > 2.0 * (1.0 + c.skin), "the box (side " + fmt(side) +
                                             ") is too small for n = " + std::to_string(c.n) +
                                             ": it must exceed twice the neighbour range");
    const double steps = (c.equilibrate_strain + c.production_strain) / (c.shear_rate * dt);
    require(steps < 1e13, "the run would take " + fmt(steps) + " steps: gamma or dt is too small");
    require(productionSteps(c) / sampleInterval(c) >= 64,
            "prod-strain = " + fmt(c.production_strain) +
                " is too short: it gives fewer than 64 samples for the error estimate");
}

std::uint64_t equilibrationSteps(const SimulationConfig& c) {
    return static_cast<std::uint64_t>(
        std::ceil(c.equilibrate_strain / (c.shear_rate * effectiveTimeStep(c)) - 1e-9));
}

std::uint64_t productionSteps(const SimulationConfig& c) {
    return std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(
               std::ceil(c.production_strain / (c.shear_rate * effectiveTimeStep(c)) - 1e-9)));
}

std::uint64_t sampleInterval(const SimulationConfig& c) {
    if (c.sample_interval > 0) return c.sample_interval;
    // About one sample per unit time sqrt(m/k) (the contact time is ~pi), and at most ~10^4
    // samples in a short production run.
    const auto per_time = static_cast<std::uint64_t>(std::ceil(1.0 / effectiveTimeStep(c)));
    if (!(c.shear_rate > 0.0)) return per_time;
    return std::max<std::uint64_t>(1, std::min(per_time, productionSteps(c) / 10000));
}

} // namespace jamsweep
