#include "cli/InvertCommand.hpp"

#include <cmath>
#include <cstdio>

#include "cli/AnalysisArguments.hpp"
#include "cli/DatabaseArgument.hpp"
#include "cli/JsonObject.hpp"
#include "cli/TextWidth.hpp"

namespace jamsweep::cli {

namespace {

using analysis::InversionPoint;
using analysis::InversionStatus;
using analysis::ModelAnalysis;

std::string csvText(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

// The direct constant-pressure run at this inversion point's (Pi*, Gamma), if any.
const analysis::DirectComparison* directAt(const ModelAnalysis& a, const InversionPoint& p) {
    for (const auto& d : a.direct)
        if (analysis::sameGridValue(d.direct.pi_target, p.pi_target) &&
            analysis::sameGridValue(d.direct.gamma, p.gamma))
            return &d;
    return nullptr;
}

std::string directJson(const std::string& law, const analysis::DirectComparison& d) {
    JsonObject j;
    j.add("law", law).add("pi_target", d.direct.pi_target).add("gamma", d.direct.gamma);
    j.add("nu", d.direct.nu.value).add("nu_err", d.direct.nu.error);
    j.add("inertial_number", d.inertial.value).add("inertial_number_err", d.inertial.error);
    j.add("friction", d.friction.value).add("friction_err", d.friction.error);
    j.add("compared", d.compared);
    if (d.compared)
        j.add("inverted_nu", d.inverted.nu)
            .add("inverted_nu_err", d.inverted.nu_err)
            .add("inverted_friction", d.inverted.friction)
            .add("inverted_friction_err", d.inverted.friction_err)
            .add("nu_deviation", d.nu_deviation)
            .add("friction_deviation", d.friction_deviation);
    else
        j.add("note", d.note);
    return j.str();
}

void printCsv(const std::vector<ModelAnalysis>& all) {
    std::printf("law,pi_target,gamma,status,nu,nu_err,inertial_number,inertial_number_err,"
                "friction,friction_err,sigma,sigma_err,note,direct_nu,direct_nu_err,"
                "direct_friction,direct_friction_err,nu_deviation,friction_deviation,"
                "sigma_pi_corr\n");
    for (const ModelAnalysis& a : all)
        for (const InversionPoint& p : a.inversion) {
            std::printf("%s,%s,%s,%s", a.table.model.law.c_str(), formatDouble(p.pi_target).c_str(),
                        formatDouble(p.gamma).c_str(), std::string(statusName(p.status)).c_str());
            const bool ok = p.status == InversionStatus::Ok;
            auto cell = [](double v, bool present) {
                std::printf(",%s", present ? formatDouble(v).c_str() : "");
            };
            cell(p.nu, ok), cell(p.nu_err, ok);
            cell(p.inertial, true), cell(p.inertial_err, true);
            cell(p.friction, ok), cell(p.friction_err, ok), cell(p.sigma, ok),
                cell(p.sigma_err, ok);
            std::printf(",%s", csvText(p.note).c_str());
            const analysis::DirectComparison* d = directAt(a, p);
            cell(d ? d->direct.nu.value : 0, d), cell(d ? d->direct.nu.error : 0, d);
            cell(d ? d->friction.value : 0, d), cell(d ? d->friction.error : 0, d);
            cell(d ? d->nu_deviation : 0, d && d->compared);
            cell(d ? d->friction_deviation : 0, d && d->compared);
            cell(p.sigma_pi_corr, ok && std::isfinite(p.sigma_pi_corr));
            std::printf("\n");
        }
}

void printJson(const std::vector<ModelAnalysis>& all) {
    std::string points, fits, direct;
    for (const ModelAnalysis& a : all) {
        for (const InversionPoint& p : a.inversion) {
            JsonObject j;
            j.add("law", a.table.model.law).add("pi_target", p.pi_target).add("gamma", p.gamma);
            j.add("status", statusName(p.status));
            if (p.status == InversionStatus::Ok)
                j.add("nu", p.nu).add("nu_err", p.nu_err);
            else
                j.addNull("nu").addNull("nu_err");
            j.add("inertial_number", p.inertial).add("inertial_number_err", p.inertial_err);
            if (p.status == InversionStatus::Ok)
                j.add("friction", p.friction)
                    .add("friction_err", p.friction_err)
                    .add("sigma", p.sigma)
                    .add("sigma_err", p.sigma_err)
                    .add("sigma_pi_corr", p.sigma_pi_corr); // null: unknown, independent
            else
                j.addNull("friction").addNull("friction_err").addNull("sigma").addNull("sigma_err");
            j.add("note", p.note);
            points += (points.empty() ? "\n" : ",\n") + j.str();
        }
        for (const auto& f : a.friction_fits) {
            JsonObject j;
            j.add("law", a.table.model.law).add("pi_target", f.pi_target);
            j.add("i_min", f.i_min).add("i_max", f.i_max);
            j.addInteger("points", f.points);
            if (f.found)
                j.add("phi", f.phi)
                    .add("phi_err", f.phi_err)
                    .add("prefactor", f.prefactor)
                    .add("chi2", f.chi2)
                    .addInteger("dof", f.dof)
                    .add("phi_err_scaled", f.error_scaled);
            else
                j.addNull("phi").addNull("phi_err").addNull("prefactor").add("problem", f.problem);
            fits += (fits.empty() ? "\n" : ",\n") + j.str();
        }
        for (const auto& d : a.direct)
            direct += (direct.empty() ? "\n" : ",\n") + directJson(a.table.model.law, d);
    }
    std::printf("{\"points\": [%s], \"phi_fits\": [%s], \"direct\": [%s]}\n", points.c_str(),
                fits.c_str(), direct.c_str());
}

void printTable(const std::vector<ModelAnalysis>& all) {
    for (const ModelAnalysis& a : all) {
        std::printf("%s\n", analysis::describe(a.table.model).c_str());
        std::printf("  %-10s %-10s %-12s %-18s %-10s %s\n", "Pi*", "Gamma", "status", "nu", "I",
                    "sigma/p");
        for (const InversionPoint& p : a.inversion) {
            char nu[48] = "", mu[48] = "";
            if (p.status == InversionStatus::Ok) {
                std::snprintf(nu, sizeof nu, "%.5f ± %.5f", p.nu, p.nu_err);
                std::snprintf(mu, sizeof mu, "%.4f ± %.4f", p.friction, p.friction_err);
            }
            std::printf("  %-10.4g %-10.4g %-12s %s %-10.4g %s%s%s\n", p.pi_target, p.gamma,
                        std::string(statusName(p.status)).c_str(), padded(nu, 18).c_str(),
                        p.inertial, p.note.empty() ? mu : padded(mu, 20).c_str(),
                        p.note.empty() ? "" : "  ", p.note.c_str());
        }
        int inverted = 0, correlated = 0;
        for (const InversionPoint& p : a.inversion)
            if (p.status == InversionStatus::Ok)
                ++inverted, correlated += std::isfinite(p.sigma_pi_corr) ? 1 : 0;
        if (inverted > correlated)
            std::printf("  sigma/p errors: %d of %d points treat the errors of Sigma and Pi as "
                        "independent (runs without their correlation, before schema 6), which "
                        "overstates them\n",
                        inverted - correlated, inverted);
        for (const auto& f : a.friction_fits) {
            if (f.found)
                std::printf("  phi (Pi* = %g, %g <= I <= %g, %d points): %.4f ± %.4f   paper 1/5  "
                            "(chi2 %.3g for %d dof%s)\n",
                            f.pi_target, f.i_min, f.i_max, f.points, f.phi, f.phi_err, f.chi2,
                            f.dof,
                            f.error_scaled ? ": one power law fits badly, the error is scaled up "
                                             "by sqrt(chi2/dof)"
                                           : "");
            else
                std::printf("  phi (Pi* = %g): not fitted: %s\n", f.pi_target, f.problem.c_str());
        }
        if (!a.direct.empty())
            std::printf("  direct constant-pressure runs against the inversion:\n  %-10s %-10s "
                        "%-18s %-18s %-8s %-18s %-18s %s\n",
                        "Pi*", "Gamma", "nu direct", "nu inverted", "dev", "sigma/p direct",
                        "sigma/p inverted", "dev");
        for (const auto& d : a.direct) {
            char nd[48], ni[48] = "", fd[48], fi[48] = "", dn[16] = "", df[16] = "";
            std::snprintf(nd, sizeof nd, "%.5f ± %.5f", d.direct.nu.value, d.direct.nu.error);
            std::snprintf(fd, sizeof fd, "%.4f ± %.4f", d.friction.value, d.friction.error);
            if (d.compared) {
                std::snprintf(ni, sizeof ni, "%.5f ± %.5f", d.inverted.nu, d.inverted.nu_err);
                std::snprintf(fi, sizeof fi, "%.4f ± %.4f", d.inverted.friction,
                              d.inverted.friction_err);
                std::snprintf(dn, sizeof dn, "%+.1fσ", d.nu_deviation);
                std::snprintf(df, sizeof df, "%+.1fσ", d.friction_deviation);
            }
            std::printf("  %-10.4g %-10.4g %s %s %s %s %s %s%s%s\n", d.direct.pi_target,
                        d.direct.gamma, padded(nd, 18).c_str(), padded(ni, 18).c_str(),
                        padded(dn, 8).c_str(), padded(fd, 18).c_str(), padded(fi, 18).c_str(),
                        d.compared ? df : padded(df, 8).c_str(), d.compared ? "" : "  ",
                        d.note.c_str());
        }
        std::printf("\n");
    }
}

} // namespace

void addInvertCommand(CLI::App& app) {
    auto args = std::make_shared<AnalysisArguments>();
    auto format = std::make_shared<std::string>("table");
    CLI::App* cmd = app.add_subcommand(
        "invert", "nu(Gamma, Pi*) and sigma/p against I at constant Pi* (read-only)");
    addAnalysisArguments(cmd, *args, AnalysisFlags::Pressures);
    cmd->add_option("--format", *format, "table, csv or json")
        ->check(CLI::IsMember({"table", "csv", "json"}))
        ->capture_default_str();
    cmd->callback([args, format]() {
        analysis::validate(args->resolved());
        const auto all = analysis::analyse(args->records(), args->resolved(), args->source());
        if (*format == "csv")
            printCsv(all);
        else if (*format == "json")
            printJson(all);
        else
            printTable(all);
    });
}

} // namespace jamsweep::cli
