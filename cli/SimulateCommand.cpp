#include "cli/SimulateCommand.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli/JsonObject.hpp"
#include "cli/NumberValidators.hpp"
#include "engine/Simulation.hpp"

namespace jamsweep::cli {

namespace {

struct SimulateOptions {
    SimulationConfig config;
    std::string law = "linear";
    double dt = 0.0;
    bool dt_given = false;
    bool nu_given = false, pi_given = false, barostat_given = false;
    long long n = 1728; // signed, so that a negative value is reported rather than wrapped
    bool json = false;
};

std::string g17(double v) {
    return formatDouble(v);
}

void printText(const SimulationConfig& c, const SimulationResult& r) {
    std::printf(
        "jamsweep simulate: law %s, N = %zu, nu = %s, Gamma = %s, eta = %s, dt = %s, seed %llu\n",
        std::string(lawName(c.law)).c_str(), c.n, g17(c.nu).c_str(), g17(c.shear_rate).c_str(),
        g17(c.eta).c_str(), g17(r.dt).c_str(), static_cast<unsigned long long>(c.seed));
    if (r.nu)
        std::printf("  constant pressure: target Pi = %s, barostat relaxation strain %s, "
                    "prepared at nu = %s\n",
                    g17(c.pi_target).c_str(), g17(c.barostat_strain).c_str(), g17(c.nu).c_str());
    struct Row {
        const char* label;
        Observable o;
    };
    const Row rows[] = {{"Sigma", kSigma},
                        {"Pi", kPi},
                        {"T", kTemperature},
                        {"Z", kCoordination},
                        {"pressure", kPressure},
                        {"N1", kN1},
                        {"N2", kN2},
                        {"dissipation", kDissipation},
                        {"elastic energy", kElasticEnergy}};
    std::printf("  %-15s %-25s %-25s %s\n", "observable", "mean", "standard error", "n_eff");
    const auto print_row = [](const char* label, const Estimate& e) {
        std::printf("  %-15s %-25s %-25s %.0f%s\n", label, g17(e.mean).c_str(),
                    g17(e.error).c_str(), e.effective_samples,
                    e.converged ? "" : "  (error not converged: a bound)");
    };
    if (r.nu) print_row("nu", *r.nu);
    for (const Row& row : rows)
        print_row(row.label, r[row.o]);
    std::printf("  correlation of the errors of Sigma and Pi: %s\n",
                std::isfinite(r.sigma_pi_correlation) ? g17(r.sigma_pi_correlation).c_str()
                                                      : "unknown");
    std::printf("  Sigma*Gamma = %s (balances the dissipation in steady state)\n",
                g17(r[kSigma].mean * c.shear_rate).c_str());
    std::printf("  strain %s averaged after %s of equilibration; %llu steps, %llu samples, %llu "
                "list builds\n",
                g17(r.strain).c_str(), g17(c.equilibrate_strain).c_str(),
                static_cast<unsigned long long>(r.steps),
                static_cast<unsigned long long>(r[kSigma].samples),
                static_cast<unsigned long long>(r.neighbour_builds));
    std::printf("  wall %s s (preparation %s s), %s particle-steps/s\n", g17(r.wall_s).c_str(),
                g17(r.preparation_s).c_str(), g17(r.particle_steps_per_s).c_str());
}

void printJson(const SimulationConfig& c, const SimulationResult& r) {
    JsonObject j;
    j.add("sigma", r[kSigma].mean).add("sigma_err", r[kSigma].error);
    j.add("pi", r[kPi].mean).add("pi_err", r[kPi].error);
    j.add("temperature", r[kTemperature].mean).add("temperature_err", r[kTemperature].error);
    j.add("coordination", r[kCoordination].mean).add("coordination_err", r[kCoordination].error);
    j.add("strain", r.strain).add("steps", r.steps).add("wall_s", r.wall_s);
    j.add("particle_steps_per_s", r.particle_steps_per_s);
    j.add("pressure", r[kPressure].mean).add("pressure_err", r[kPressure].error);
    j.add("n1", r[kN1].mean).add("n1_err", r[kN1].error);
    j.add("n2", r[kN2].mean).add("n2_err", r[kN2].error);
    j.add("dissipation", r[kDissipation].mean).add("dissipation_err", r[kDissipation].error);
    j.add("elastic_energy", r[kElasticEnergy].mean)
        .add("elastic_energy_err", r[kElasticEnergy].error);
    j.add("sigma_neff", r[kSigma].effective_samples).add("pi_neff", r[kPi].effective_samples);
    j.add("sigma_pi_corr", r.sigma_pi_correlation);
    bool converged = true;
    for (const Estimate& e : r.estimates)
        converged = converged && e.converged;
    if (r.nu) converged = converged && r.nu->converged;
    j.add("errors_converged", converged);
    // at constant pressure nu is measured: its mean and error, and the starting value apart
    j.add("law", lawName(c.law)).add("n", static_cast<std::uint64_t>(c.n));
    j.add("nu", r.nu ? r.nu->mean : c.nu);
    if (r.nu) {
        j.add("nu_err", r.nu->error).add("nu_neff", r.nu->effective_samples);
        j.add("ensemble", ensembleName(c.ensemble)).add("pi_target", c.pi_target);
        j.add("barostat_strain", c.barostat_strain).add("nu_initial", c.nu);
        j.add("box_lz", r.box_side);
    }
    j.add("gamma", c.shear_rate).add("eta", c.eta).add("dt", r.dt).add("seed", c.seed);
    j.add("samples", r[kSigma].samples).add("neighbour_builds", r.neighbour_builds);
    j.add("preparation_s", r.preparation_s);
    std::printf("%s\n", j.str().c_str());
}

} // namespace

void addSimulateCommand(CLI::App& app) {
    auto opt = std::make_shared<SimulateOptions>();
    CLI::App* cmd = app.add_subcommand(
        "simulate", "Run one sheared point, at constant volume (--nu) or constant pressure (--pi)");
    SimulationConfig& c = opt->config;
    cmd->add_option("--nu", c.nu,
                    "Volume fraction nu; with --pi the one the packing is prepared at (default " +
                        formatDouble(kDefaultInitialVolumeFraction) + ")");
    cmd->add_option("--pi", c.pi_target,
                    "Constant pressure: the target normal stress Pi = P_zz a/k (nu is measured)");
    cmd->add_option("--barostat-strain", c.barostat_strain,
                    "Constant pressure: the barostat's relaxation time in units of strain")
        ->capture_default_str();
    cmd->add_option("--gamma", c.shear_rate, "Dimensionless shear rate Gamma = gamma sqrt(m/k)")
        ->required();
    cmd->add_option("--n", opt->n, "Number of particles, a positive multiple of 4")
        ->capture_default_str();
    cmd->add_option("--law", opt->law, "Contact law: linear, hertz or hertz-relative")
        ->capture_default_str();
    cmd->add_option("--eta", c.eta, "Damping input, eta/sqrt(k m) for the linear law")
        ->capture_default_str();
    cmd->add_option("--dt", opt->dt,
                    "Time step in sqrt(m/k) (default: the law's, see docs/timestep.md)");
    cmd->add_option("--seed", c.seed, "Seed of the random packing (>= 1, as in campaign files)")
        ->check(positiveInteger())
        ->capture_default_str();
    cmd->add_option("--equil-strain", c.equilibrate_strain, "Strain discarded before averaging")
        ->capture_default_str();
    cmd->add_option("--prod-strain", c.production_strain, "Strain averaged over")
        ->capture_default_str();
    cmd->add_option("--skin", c.skin, "Verlet skin in a")->capture_default_str();
    cmd->add_flag("--json", opt->json, "Print one JSON object");
    cmd->callback([opt]() {
        SimulationConfig config = opt->config;
        if (opt->n <= 0)
            throwInvalid("n must be a positive multiple of 4, got " + std::to_string(opt->n));
        config.n = static_cast<std::size_t>(opt->n);
        config.law = parseLaw(opt->law);
        if (opt->dt_given) config.dt = opt->dt;
        if (opt->pi_given) {
            config.ensemble = Ensemble::ConstantPressure;
            if (!opt->nu_given) config.nu = kDefaultInitialVolumeFraction;
        } else if (!opt->nu_given) {
            throwInvalid("--nu is required (or --pi for a constant-pressure run)");
        } else if (opt->barostat_given) {
            throwInvalid("--barostat-strain needs --pi (a constant-pressure run)");
        }
        validate(config);
        Simulation sim(config);
        const SimulationResult r = sim.run();
        if (opt->json)
            printJson(config, r);
        else
            printText(config, r);
    });
    cmd->parse_complete_callback([opt, cmd]() {
        opt->dt_given = cmd->count("--dt") > 0;
        opt->nu_given = cmd->count("--nu") > 0;
        opt->pi_given = cmd->count("--pi") > 0;
        opt->barostat_given = cmd->count("--barostat-strain") > 0;
    });
}

} // namespace jamsweep::cli
