#include "cli/FitCommand.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "analysis/NumberText.hpp"
#include "cli/AnalysisArguments.hpp"
#include "cli/DatabaseArgument.hpp"
#include "cli/JsonObject.hpp"
#include "cli/TextWidth.hpp"

namespace jamsweep::cli {

namespace {

using analysis::ModelAnalysis;

std::string pm(double v, double e) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4f ± %.4f", v, e);
    return buf;
}

std::string versus(double v, double e, std::optional<double> paper, const char* text) {
    if (!paper || !(std::isfinite(e) && e > 0.0)) return "";
    char buf[96];
    std::snprintf(buf, sizeof buf, "paper %s  (%+.1f sigma)", text, (v - *paper) / e);
    return buf;
}

// A value, then what it is set against (if anything: no padding and no trailing space then).
std::string beside(const std::string& value, const std::string& against, std::size_t width = 20) {
    return against.empty() ? value : padded(value, width, 1) + against;
}

void printTable(const std::vector<ModelAnalysis>& all) {
    for (const ModelAnalysis& a : all) {
        const auto& c = a.critical;
        std::string campaigns;
        for (const auto& name : a.table.campaigns)
            campaigns += (campaigns.empty() ? "" : ", ") + name;
        if (a.table.points.empty()) {
            std::printf("%s (campaigns: %s): no constant-volume results (%zu constant-pressure "
                        "state points); nothing to fit\n\n",
                        analysis::describe(a.table.model).c_str(), campaigns.c_str(),
                        a.table.direct.size());
            continue;
        }
        // An empty window (a gamma-min above every Gamma) has no ends to print; the problem
        // below says why.
        if (c.gamma_hi > c.gamma_lo)
            std::printf("%s (campaigns: %s); window %g <= Gamma <= %g\n",
                        analysis::describe(a.table.model).c_str(), campaigns.c_str(), c.gamma_lo,
                        c.gamma_hi);
        else
            std::printf("%s (campaigns: %s)\n", analysis::describe(a.table.model).c_str(),
                        campaigns.c_str());
        auto one = [](const analysis::Crossing& x) {
            return x.found ? pm(x.nu, x.nu_err) : std::string("none");
        };
        if (!c.found) {
            std::printf("  nu_c   not found: %s\n", c.problem.c_str());
        } else {
            std::printf("  nu_c   %-20s (from Sigma %s, from Pi %s)\n",
                        pm(c.nu_c, c.nu_c_err).c_str(), one(c.from_sigma).c_str(),
                        one(c.from_pi).c_str());
            std::printf("  alpha  %s\n",
                        beside(pm(c.alpha.value, c.alpha.error),
                               versus(c.alpha.value, c.alpha.error, a.paper.alpha, "5/7 = 0.7143"))
                            .c_str());
            std::printf("  beta   %s\n",
                        beside(pm(c.beta.value, c.beta.error),
                               versus(c.beta.value, c.beta.error, a.paper.beta, "4/7 = 0.5714"))
                            .c_str());
            const std::string phi_vs =
                versus(c.phi, c.phi_err, a.paper.phi_relation, "1/5 = 0.2000");
            std::printf("  phi    %s   [2(alpha - beta)/(2 - beta)]\n",
                        beside(pm(c.phi, c.phi_err), phi_vs).c_str());
        }
        // The paper's ~0.9 is for the two volume fractions nearest nu_c; fitted on every nu (no
        // nu_c) the exponent is printed, not compared.
        // Every Gamma at those nu, as the paper's Fig. 4: the window above does not apply.
        if (a.energy.found) {
            std::string nus;
            for (double nu : a.energy.fit_nus)
                nus += (nus.empty() ? "" : ", ") + analysis::numberText(nu, "%g");
            std::printf(
                "  energy balance exponent %s\n    (%d points at %s and every "
                "Gamma, %g to %g: the window is for nu_c and the exponents)\n",
                beside(pm(a.energy.exponent, a.energy.exponent_err),
                       a.energy.near_nu_c ? versus(a.energy.exponent, a.energy.exponent_err,
                                                   a.paper.energy_exponent, "~0.9")
                                          : "(over every nu, no nu_c: not the paper's quantity)",
                       0)
                    .c_str(),
                a.energy.fit_points, a.energy.near_nu_c ? ("nu = " + nus).c_str() : "every nu",
                a.energy.gamma_min, a.energy.gamma_max);
        } else
            std::printf("  energy balance exponent not fitted: %s\n", a.energy.problem.c_str());
        const auto bad = a.imprecise();
        std::printf("  %zu of %zu state points above 3%% relative error in Sigma or Pi\n\n",
                    bad.size(), a.table.points.size());
    }
}

std::string crossingJson(const analysis::Crossing& x) {
    JsonObject j;
    if (x.found)
        j.add("nu", x.nu).add("nu_err", x.nu_err);
    else
        j.addNull("nu").addNull("nu_err").add("problem", x.problem);
    return j.str();
}

void printJson(const std::vector<ModelAnalysis>& all) {
    JsonObject top;
    for (const ModelAnalysis& a : all) {
        const auto& c = a.critical;
        JsonObject j;
        j.addInteger("n", a.table.model.n)
            .add("eta", a.table.model.eta)
            .add("dt", a.table.model.dt);
        if (c.gamma_hi > c.gamma_lo)
            j.add("gamma_min", c.gamma_lo).add("gamma_max", c.gamma_hi);
        else // an empty window, or no constant-volume results: the problem says which
            j.addNull("gamma_min").addNull("gamma_max");
        const char* keys[] = {"nu_c", "nu_c_err", "alpha", "alpha_err",
                              "beta", "beta_err", "phi",   "phi_err"};
        const double values[] = {c.nu_c,       c.nu_c_err,   c.alpha.value, c.alpha.error,
                                 c.beta.value, c.beta.error, c.phi,         c.phi_err};
        for (int k = 0; k < 8; ++k)
            c.found ? j.add(keys[k], values[k]) : j.addNull(keys[k]);
        if (!c.found) j.add("problem", c.problem);
        j.addJson("nu_c_from_sigma", crossingJson(c.from_sigma));
        j.addJson("nu_c_from_pi", crossingJson(c.from_pi));
        // near_nu_c: on the two volume fractions nearest nu_c, as the paper's ~0.9; false: on
        // every one (no nu_c), not the paper's quantity.
        std::string nus;
        for (double nu : a.energy.fit_nus)
            nus += (nus.empty() ? "" : ", ") + analysis::numberText(nu, "%.17g");
        if (a.energy.found)
            j.add("energy_exponent", a.energy.exponent)
                .add("energy_exponent_err", a.energy.exponent_err)
                .addInteger("energy_fit_points", a.energy.fit_points)
                .add("energy_gamma_min", a.energy.gamma_min)
                .add("energy_gamma_max", a.energy.gamma_max);
        else
            j.addNull("energy_exponent")
                .addNull("energy_exponent_err")
                .addInteger("energy_fit_points", a.energy.fit_points)
                .addNull("energy_gamma_min")
                .addNull("energy_gamma_max")
                .add("energy_problem", a.energy.problem);
        j.add("energy_near_nu_c", a.energy.near_nu_c).addJson("energy_fit_nus", "[" + nus + "]");
        j.addInteger("points", static_cast<std::int64_t>(a.table.points.size()));
        j.addInteger("points_above_3_percent", static_cast<std::int64_t>(a.imprecise().size()));
        JsonObject paper;
        auto opt = [&](const char* k, std::optional<double> v) {
            v ? paper.add(k, *v) : paper.addNull(k);
        };
        opt("alpha", a.paper.alpha);
        opt("beta", a.paper.beta);
        opt("phi", a.paper.phi_relation); // the relation's, as "phi" above
        opt("phi_constant_pressure", a.paper.phi);
        j.addJson("paper", paper.str());
        top.addJson(analysis::modelSlug(a.table.model, all), j.str());
    }
    std::printf("%s\n", top.str().c_str());
}

} // namespace

void addFitCommand(CLI::App& app) {
    auto args = std::make_shared<AnalysisArguments>();
    auto json = std::make_shared<bool>(false);
    CLI::App* cmd =
        app.add_subcommand("fit", "nu_c, alpha, beta and phi per contact law (read-only)");
    addAnalysisArguments(cmd, *args, AnalysisFlags::Window);
    cmd->add_flag("--json", *json,
                  "One JSON object, keyed by model: its law, or law-n<N>-eta<E>-dt<DT> when models "
                  "share a law (the prefix of report's file names); each carries n, eta and dt");
    cmd->callback([args, json]() {
        analysis::AnalysisOptions o = args->resolved();
        o.invert = false;
        analysis::validate(o);
        const auto all = analysis::analyse(args->records(), o, args->source());
        *json ? printJson(all) : printTable(all);
    });
}

} // namespace jamsweep::cli
