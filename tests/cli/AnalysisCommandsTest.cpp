// fit, invert and report as a user meets them: on a small real campaign, on a synthetic database
// whose answers are known, and on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "Refusal.hpp"
#include "RunBinary.hpp"
#include "store/ResultStore.hpp"
#include "tests/analysis/SyntheticTable.hpp"

namespace fs = std::filesystem;
using jamsweep::test::isRefusal;
using jamsweep::test::lineCount;
using jamsweep::test::Outcome;
using jamsweep::test::runJamsweep;

namespace {

fs::path freshDir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("jamsweep-analysis-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

const char* kTiny = R"toml(
[campaign]
name = "tiny"
[model]
n = 256
[run]
equilibrate_strain = 0.3
production_strain = 0.8
[grid]
nu = [0.60, 0.64, 0.68]
gamma = { from = 1e-1, to = 1e-2, per_decade = 2 }
)toml";

// A small real campaign, run once and shared.
const fs::path& tinyDatabase() {
    static const fs::path db = [] {
        const fs::path d = freshDir("tiny");
        std::ofstream(d / "tiny.toml") << kTiny;
        const Outcome o = runJamsweep("run " + (d / "tiny.toml").string() + " --threads 2");
        EXPECT_EQ(o.exit_code, 0) << o.out;
        return d / "tiny.sqlite";
    }();
    return db;
}

const char* kTinyPressure = R"toml(
[campaign]
name = "tiny-pressure"
[model]
n = 256
[run]
ensemble = "constant-pressure"
equilibrate_strain = 0.5
production_strain = 2.0
[grid]
pi = [0.02]
gamma = [3.16227766017e-2, 1e-2]
)toml";

// The tiny campaign's database with direct constant-pressure runs added at two of its Gamma.
const fs::path& mixedDatabase() {
    static const fs::path db = [] {
        const fs::path d = freshDir("mixed");
        fs::copy_file(tinyDatabase(), d / "mixed.sqlite");
        std::ofstream(d / "tiny-pressure.toml") << kTinyPressure;
        const Outcome o = runJamsweep("run " + (d / "tiny-pressure.toml").string() + " --db " +
                                      (d / "mixed.sqlite").string() + " --threads 2");
        EXPECT_EQ(o.exit_code, 0) << o.out;
        return d / "mixed.sqlite";
    }();
    return db;
}

// The synthetic model of tests/analysis/SyntheticTable.hpp, noise-free, stored as campaign
// `name` of `law` (its task keys and hashes prefixed with the name).
void addSyntheticCampaign(jamsweep::ResultStore& store, const std::string& name,
                          jamsweep::ContactLawKind law) {
    using namespace jamsweep;
    const std::int64_t c = store.upsertCampaign(name, name + ".toml", "", "0");
    const analysis::ModelTable t = test::syntheticTable(test::SyntheticModel{}, nullptr);
    int k = 0;
    for (const analysis::StatePoint& p : t.points) {
        TaskSpec s;
        s.key = name + "-" + std::to_string(k);
        s.hash = "h" + name + std::to_string(k++);
        s.config.law = law;
        s.config.nu = p.nu;
        s.config.shear_rate = p.gamma;
        s.config.dt = 0.05;
        s.cost = 1.0;
        s.run_file = s.hash + ".h5";
        const std::int64_t id = store.addTask(c, s);
        SimulationResult r;
        for (auto& e : r.estimates)
            e.mean = 1.0, e.error = 0.01, e.effective_samples = 50, e.converged = true;
        r.estimates[kSigma].mean = p.sigma.value;
        r.estimates[kSigma].error = p.sigma.error;
        r.estimates[kPi].mean = p.pi.value;
        r.estimates[kPi].error = p.pi.error;
        r.estimates[kTemperature].mean = p.temperature.value;
        r.estimates[kTemperature].error = p.temperature.error;
        r.estimates[kDissipation].mean = p.dissipation.value;
        r.estimates[kDissipation].error = p.dissipation.error;
        r.strain = 10;
        store.markRunning(id, "test", "test");
        store.markDone(id, r, 1.0);
    }
}

const fs::path& syntheticDatabase() {
    static const fs::path db = [] {
        const fs::path path = freshDir("synthetic") / "synthetic.sqlite";
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(path);
        addSyntheticCampaign(store, "synthetic", jamsweep::ContactLawKind::Linear);
        return path;
    }();
    return db;
}

double jsonNumber(const std::string& json, const std::string& key) {
    const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
    std::smatch m;
    if (!std::regex_search(json, m, re)) return NAN;
    return std::stod(m[1]);
}

} // namespace

TEST(FitCommand, RecoversTheSyntheticModelFromADatabase) {
    const Outcome o = runJamsweep("fit --db " + syntheticDatabase().string() + " --json");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_EQ(o.out.rfind("{\"linear\": {", 0), 0u) << o.out;
    const jamsweep::test::SyntheticModel m;
    EXPECT_NEAR(jsonNumber(o.out, "nu_c"), m.nu_c, 1e-6) << o.out;
    EXPECT_NEAR(jsonNumber(o.out, "alpha"), m.alpha, 1e-6);
    EXPECT_NEAR(jsonNumber(o.out, "beta"), m.beta, 1e-6);
    EXPECT_NEAR(jsonNumber(o.out, "phi"), 0.2, 1e-6);
    for (const char* key : {"nu_c_err", "alpha_err", "beta_err", "phi_err"})
        EXPECT_TRUE(std::isfinite(jsonNumber(o.out, key))) << key;
    // nu_c found: the energy exponent is the one on the two fractions nearest it.
    EXPECT_NE(o.out.find("\"energy_near_nu_c\": true, \"energy_fit_nus\": [0.64"),
              std::string::npos)
        << o.out;
    // ... at every Gamma of those two: 18 points, 1e-5 to 1e-1.
    EXPECT_EQ(jsonNumber(o.out, "energy_fit_points"), 18) << o.out;
    EXPECT_NEAR(jsonNumber(o.out, "energy_gamma_min"), 1e-5, 1e-18) << o.out;
    EXPECT_NEAR(jsonNumber(o.out, "energy_gamma_max"), 0.1, 1e-15) << o.out;
    const Outcome table = runJamsweep("fit " + syntheticDatabase().string());
    ASSERT_EQ(table.exit_code, 0) << table.out;
    EXPECT_NE(table.out.find("paper 5/7"), std::string::npos) << table.out;
}

TEST(FitCommand, AWindowPastedBackFromItsSixDigitsIsTheSameWindow) {
    // fit prints 10^-4.5 as 3.16228e-05 and 10^-2.5 as 0.00316228; given back as bounds they
    // must select the same five Gamma as the exact values, not drop the ends.
    const std::string db = syntheticDatabase().string();
    const Outcome exact = runJamsweep("fit --json " + db +
                                      " --gamma-min 3.1622776601683795e-05 --gamma-max "
                                      "0.0031622776601683794");
    const Outcome printed =
        runJamsweep("fit --json " + db + " --gamma-min 3.16228e-05 --gamma-max 0.00316228");
    ASSERT_EQ(exact.exit_code, 0) << exact.out;
    ASSERT_EQ(printed.exit_code, 0) << printed.out;
    EXPECT_NEAR(jsonNumber(printed.out, "gamma_min"), std::pow(10.0, -4.5), 1e-15) << printed.out;
    for (const char* key : {"nu_c_err", "alpha_err", "beta_err", "phi_err"})
        EXPECT_EQ(jsonNumber(printed.out, key), jsonNumber(exact.out, key)) << key;
    // An upper end a little below its Gamma (10^-2.5 cut to 0.00316227, 2.4e-6 under it) keeps
    // it as well: the tolerance holds at both ends.
    const Outcome cut =
        runJamsweep("fit --json " + db + " --gamma-min 3.16228e-05 --gamma-max 0.00316227");
    ASSERT_EQ(cut.exit_code, 0) << cut.out;
    for (const char* key : {"nu_c_err", "alpha_err", "beta_err", "phi_err"})
        EXPECT_EQ(jsonNumber(cut.out, key), jsonNumber(exact.out, key)) << key;
    // The four-Gamma window that dropping 10^-2.5 would give has other errors.
    const Outcome four =
        runJamsweep("fit --json " + db + " --gamma-min 3.16228e-05 --gamma-max 0.002");
    EXPECT_NE(jsonNumber(four.out, "alpha_err"), jsonNumber(exact.out, "alpha_err")) << four.out;
}

TEST(FitCommand, WithoutNuCTheTextStillGivesTheEnergyExponentAndThePrecision) {
    // An empty window: no nu_c, no window ends to print, yet the energy balance (over every nu,
    // not compared with the paper) and the 3% count are there, as in --json.
    const std::string db = syntheticDatabase().string();
    const Outcome o = runJamsweep("fit " + db + " --gamma-min 10");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_EQ(o.out.find("<= Gamma <="), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("nu_c   not found: the Gamma window is empty"), std::string::npos)
        << o.out;
    EXPECT_NE(o.out.find("energy balance exponent"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("not the paper's quantity"), std::string::npos) << o.out;
    EXPECT_EQ(o.out.find("paper ~0.9"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("0 of 99 state points above 3%"), std::string::npos) << o.out;
    // Which points: every Gamma of every nu, whatever the window.
    EXPECT_NE(o.out.find("(99 points at every nu and every Gamma, 1e-05 to 0.1: the window "
                         "is for nu_c and the exponents)"),
              std::string::npos)
        << o.out;
    const Outcome j = runJamsweep("fit --json " + db + " --gamma-min 10");
    ASSERT_EQ(j.exit_code, 0) << j.out;
    EXPECT_NE(j.out.find("\"gamma_min\": null, \"gamma_max\": null"), std::string::npos) << j.out;
    EXPECT_NE(j.out.find("\"energy_near_nu_c\": false, \"energy_fit_nus\": [0.62"),
              std::string::npos)
        << j.out;
}

TEST(InvertCommand, ReportsOutOfRangePointsAndFitsPhi) {
    const Outcome o = runJamsweep("invert --db " + syntheticDatabase().string() +
                                  " --pi 1e-3 --pi 50 --format csv");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_EQ(lineCount(o.out), 1 + 2 * 9) << o.out; // header + 9 Gamma values per target
    EXPECT_NE(o.out.find(",above_range,"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find(",ok,"), std::string::npos) << o.out;
    const Outcome j =
        runJamsweep("invert --db " + syntheticDatabase().string() + " --pi 1e-3 --format json");
    ASSERT_EQ(j.exit_code, 0) << j.out;
    EXPECT_NE(j.out.find("\"phi_fits\": ["), std::string::npos) << j.out;
    // The fit's quality comes with it, as in the report: chi2 for dof = points - 2, at the
    // first of a few pressures where at least 3 Gamma invert (in a wide I window).
    std::string fit, pi;
    for (const char* p : {"3e-4", "1e-3", "3e-3", "1e-2", "3e-2"}) {
        const Outcome wide = runJamsweep("invert --db " + syntheticDatabase().string() + " --pi " +
                                         p + " --i-min 1e-6 --i-max 10 --format json");
        ASSERT_EQ(wide.exit_code, 0) << wide.out;
        const auto at = wide.out.find("\"phi_fits\": [");
        ASSERT_NE(at, std::string::npos) << wide.out;
        fit = wide.out.substr(at);
        pi = p;
        if (jsonNumber(fit, "points") >= 3) break;
    }
    ASSERT_GE(jsonNumber(fit, "points"), 3) << fit;
    EXPECT_EQ(jsonNumber(fit, "dof"), jsonNumber(fit, "points") - 2) << fit;
    EXPECT_GE(jsonNumber(fit, "chi2"), 0.0) << fit;
    EXPECT_NE(fit.find("\"phi_err_scaled\": "), std::string::npos) << fit;
    const Outcome t = runJamsweep("invert --db " + syntheticDatabase().string() + " --pi " + pi +
                                  " --i-min 1e-6 --i-max 10");
    EXPECT_TRUE(std::regex_search(t.out, std::regex("phi \\(Pi\\* = .*\\(chi2 [0-9.e+-]+ for "
                                                    "[0-9]+ dof")))
        << t.out;
}

TEST(AnalysisCommands, BadInputGetsOneLineAndExitCode2) {
    const std::string db = syntheticDatabase().string();
    const std::pair<std::string, std::string> cases[] = {
        {"invert --db " + db + " --pi -1", "pi"},
        {"invert --db " + db + " --pi 1e-3 --i-min 0.5 --i-max 0.1", "i-max"},
        {"invert --db " + db + " --pi 1e-3 --gamma-min 1e-2", "--gamma-min"}, // no window there
        {"fit --db " + db + " --campaign nosuch", "campaign"},
        {"fit --db " + db + " --gamma-max -3", "gamma-max"},
        {"fit --db " + db + " --gamma-min 0", "gamma-min"},
        {"fit --db " + db + " --gamma-min 1e-3 --gamma-max 1e-4", "gamma-max"},
        {"topup --db " + db + " --gamma-max 1e-3 --out " +
             (freshDir("bad-topup") / "x.toml").string(),
         "gamma-max"},
        {"topup --db " + db + " --out " + (freshDir("bad-topup") / "x.v2.toml").string(), "--name"},
        {"topup --db " + db + " --name synthetic --out " +
             (freshDir("bad-topup") / "x.toml").string(),
         "already holds a campaign 'synthetic'"},
        {"topup --db " + db + " --out /nonexistent-jamsweep-dir/x.toml", "is not a directory"},
        {"report --db " + db, "--out"},
    };
    for (const auto& [args, word] : cases)
        EXPECT_TRUE(isRefusal(runJamsweep(args), 2, word)) << args;
    const Outcome missing = runJamsweep("fit --db /nonexistent/x.sqlite");
    EXPECT_NE(missing.exit_code, 0);
    EXPECT_EQ(lineCount(missing.out), 1) << missing.out;
    EXPECT_FALSE(fs::exists("/nonexistent/x.sqlite"));
}

TEST(ReportCommand, WritesEveryFileItPromisesFromARealCampaign) {
    const fs::path out = freshDir("report");
    const Outcome o = runJamsweep("report " + tinyDatabase().string() + " --out " + out.string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_NE(o.out.find("open " + out.string() + "/report.md"), std::string::npos) << o.out;
    for (const char* f :
         {"linear-flow-curves.csv", "linear-nu-c.csv", "linear-windows.csv",
          "linear-energy-balance.csv", "linear-inversion.csv", "linear-friction-fits.csv",
          "report.md", "linear-sigma-gamma.gp", "linear-pi-gamma.gp", "linear-energy-balance.gp",
          "linear-sigma-gamma.png", "linear-pi-gamma.png", "linear-energy-balance.png"}) {
        ASSERT_TRUE(fs::exists(out / f)) << f;
        EXPECT_GT(fs::file_size(out / f), 50u) << f;
    }
    std::ifstream png(out / "linear-sigma-gamma.png", std::ios::binary);
    char magic[8] = {};
    png.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
    // Every state point of the campaign is in the flow-curve CSV: 3 nu x 3 Gamma, plus a header.
    std::ifstream csv(out / "linear-flow-curves.csv");
    std::string line;
    int rows = 0;
    while (std::getline(csv, line))
        ++rows;
    EXPECT_EQ(rows, 1 + 9);
    std::ifstream md(out / "report.md");
    const std::string text((std::istreambuf_iterator<char>(md)), {});
    EXPECT_NE(text.find("## linear, N = 256"), std::string::npos) << text;
    EXPECT_NE(text.find("Campaigns: tiny"), std::string::npos) << text;
    EXPECT_NE(text.find("![linear-sigma-gamma](linear-sigma-gamma.png)"), std::string::npos);
    // The count of runs with unconverged blocking errors is the database's.
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        text, m,
        std::regex(
            "Error bars: ([0-9]+) of 9 runs have an observable whose blocking error did not")))
        << text;
    auto store = jamsweep::ResultStore::openForReading(tinyDatabase());
    EXPECT_EQ(
        std::stoll(m[1]),
        store.database().queryInt("SELECT count(*) FROM task_results WHERE errors_converged = 0"));
    EXPECT_NE(text.find("and 9 of 9 state points rest on a single run"), std::string::npos) << text;
    // Each point above 3% says how many runs in all would bring it to 3% (errors ~ 1/sqrt(runs)).
    const std::regex above("Σ ([0-9.]+)%, Π ([0-9.]+)%, ([0-9]+) runs?; about ([0-9]+) for 3%");
    int listed = 0;
    for (std::sregex_iterator it(text.begin(), text.end(), above), end; it != end; ++it, ++listed) {
        const double rel = std::max(std::stod((*it)[1]), std::stod((*it)[2]));
        const int runs = std::stoi((*it)[3]), needed = std::stoi((*it)[4]);
        EXPECT_GT(rel, 3.0);
        EXPECT_GE(needed, static_cast<int>(std::ceil(runs * std::pow((rel - 0.05) / 3.0, 2))));
        EXPECT_LE(needed, static_cast<int>(std::ceil(runs * std::pow((rel + 0.05) / 3.0, 2))));
    }
    std::smatch count;
    ASSERT_TRUE(std::regex_search(text, count, std::regex("Precision: ([0-9]+) of 9")));
    EXPECT_EQ(listed, std::stoi(count[1])) << text;
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(ReportCommand, WithoutGnuplotItSaysSoAndStillWritesTheData) {
    const fs::path out = freshDir("report-nognuplot");
    const Outcome o = runJamsweep("report " + tinyDatabase().string() + " --out " + out.string() +
                                  " --gnuplot /nonexistent/gnuplot");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_NE(o.out.find("gnuplot is not installed"), std::string::npos) << o.out;
    EXPECT_TRUE(fs::exists(out / "linear-flow-curves.csv"));
    EXPECT_TRUE(fs::exists(out / "linear-sigma-gamma.gp"));
    EXPECT_TRUE(fs::exists(out / "report.md"));
    EXPECT_FALSE(fs::exists(out / "linear-sigma-gamma.png"));
    // A file in the way of the output directory is refused, and left as it was.
    std::ofstream(out / "file") << "keep";
    const Outcome refused =
        runJamsweep("report " + tinyDatabase().string() + " --out " + (out / "file").string());
    EXPECT_EQ(refused.exit_code, 2) << refused.out;
    std::ifstream kept(out / "file");
    std::string k;
    kept >> k;
    EXPECT_EQ(k, "keep");
}

TEST(InvertCommand, OverlaysDirectConstantPressureRunsOnTheInversion) {
    const Outcome o = runJamsweep("invert " + mixedDatabase().string() + " --format json");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    // The paper's two pressures plus the direct runs' 0.02 are inverted.
    EXPECT_NE(o.out.find("\"pi_target\": 0.02,"), std::string::npos) << o.out;
    const auto at = o.out.find("\"direct\": [");
    ASSERT_NE(at, std::string::npos) << o.out;
    const std::string direct = o.out.substr(at);
    int compared = 0;
    for (auto p = direct.find("\"compared\": true"); p != std::string::npos;
         p = direct.find("\"compared\": true", p + 1))
        ++compared;
    EXPECT_GE(compared, 1) << direct;
    // Same model, same N: the ensembles agree. Short runs of 256 particles have optimistic
    // blocking errors (about 1.4x at strain 30, more at strain 2), so the bound is loose; a
    // wrong ensemble or unit would be off by tens of sigma.
    const double dev = jsonNumber(direct, "friction_deviation");
    EXPECT_LT(std::abs(dev), 6.0) << direct;
    const double nu_dev = jsonNumber(direct, "nu_deviation");
    EXPECT_LT(std::abs(nu_dev), 6.0) << direct;
    // The inverted values come with their errors: the deviation is their difference over both.
    EXPECT_NEAR(nu_dev,
                (jsonNumber(direct, "nu") - jsonNumber(direct, "inverted_nu")) /
                    std::hypot(jsonNumber(direct, "nu_err"), jsonNumber(direct, "inverted_nu_err")),
                1e-9 * std::max(1.0, std::abs(nu_dev)))
        << direct;
    EXPECT_NEAR(dev,
                (jsonNumber(direct, "friction") - jsonNumber(direct, "inverted_friction")) /
                    std::hypot(jsonNumber(direct, "friction_err"),
                               jsonNumber(direct, "inverted_friction_err")),
                1e-9 * std::max(1.0, std::abs(dev)))
        << direct;
    const Outcome table = runJamsweep("invert " + mixedDatabase().string() + " --pi 0.02");
    ASSERT_EQ(table.exit_code, 0) << table.out;
    EXPECT_NE(table.out.find("direct constant-pressure runs"), std::string::npos) << table.out;
}

TEST(ReportCommand, SetsAlphaAgainstTheLaterMeasurementWithBothErrors) {
    const fs::path out = freshDir("report-later");
    const Outcome o =
        runJamsweep("report " + syntheticDatabase().string() + " --out " + out.string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    std::ifstream md(out / "report.md");
    const std::string text((std::istreambuf_iterator<char>(md)), {});
    const std::regex row(
        "\\| α, against later work \\| ([0-9.]+) ± ([0-9.]+) \\| 0\\.640 ± 0\\.020 "
        "\\(Hatano 2008, arXiv:0804\\.0477\\) \\| ([-+][0-9.]+)σ \\(combined error\\)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, row)) << text;
    const double alpha = std::stod(m[1]), err = std::stod(m[2]), pull = std::stod(m[3]);
    EXPECT_NEAR(alpha, jamsweep::test::SyntheticModel().alpha, 1e-3);
    EXPECT_NEAR(pull, (alpha - 0.64) / std::hypot(err, 0.02), 0.06);
}

TEST(ReportCommand, TheSummaryGivesTheFrictionFitsChiSquareAndTheGapsThatHideNuC) {
    const fs::path out = freshDir("report-summary");
    // At Pi* = 2e-3 the synthetic flow curves invert at three Gamma, with I from 2e-4 to 2e-3.
    Outcome o = runJamsweep("report " + syntheticDatabase().string() + " --out " + out.string() +
                            " --pi 2e-3 --i-min 1e-4 --i-max 1e-2");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    std::string text = jamsweep::test::slurp(out / "report.md");
    // Each fitted phi carries the chi^2 and degrees of freedom of its CSV row.
    std::ifstream csv(out / "linear-friction-fits.csv");
    std::string line;
    std::getline(csv, line); // pi_target,i_min,i_max,points,phi,phi_err,prefactor,chi2,dof,problem
    int fitted = 0;
    while (std::getline(csv, line)) {
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string cell; std::getline(ss, cell, ',');)
            f.push_back(cell);
        if (f.size() < 9 || f[8].empty() || std::stoi(f[8]) <= 0) continue;
        char chi2[64];
        std::snprintf(chi2, sizeof chi2, "(χ² = %.3g for %d) | 1/5 |", std::stod(f[7]),
                      std::stoi(f[8]));
        EXPECT_NE(text.find(chi2), std::string::npos) << chi2 << "\n" << text;
        ++fitted;
    }
    EXPECT_GE(fitted, 1) << text;
    // nu_c found: the energy exponent is fitted near it and set against the paper's 0.9.
    EXPECT_TRUE(std::regex_search(
        text, std::regex("energy balance: ν T\\^\\{3/2\\} ∝ \\(ΣΓ\\)\\^p, ν = [0-9.]+, [0-9.]+ \\| "
                         "[0-9.]+ ± [0-9.]+ \\| ≈ 0\\.9 \\| [-+][0-9.]+σ")))
        << text;

    // Without the slowest rate above nu_c (a campaign still running), the default window keeps
    // only the fractions below nu_c: the summary names those left out and the Gamma they lack,
    // and no longer sets an every-nu energy exponent against the paper's near-nu_c one.
    const fs::path gaps = freshDir("report-gaps") / "gaps.sqlite";
    fs::copy_file(syntheticDatabase(), gaps);
    {
        auto store = jamsweep::ResultStore::openForWriting(gaps);
        store.database().exec("DELETE FROM task_results WHERE task_id IN (SELECT id FROM tasks "
                              "WHERE nu > 0.6425 AND gamma < 2e-5)");
        store.database().exec(
            "UPDATE tasks SET status = 'pending' WHERE nu > 0.6425 AND gamma < 2e-5");
    }
    const fs::path out_gaps = freshDir("report-gaps-out");
    o = runJamsweep("report " + gaps.string() + " --out " + out_gaps.string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    text = jamsweep::test::slurp(out_gaps / "report.md");
    EXPECT_NE(text.find("| linear | ν_c | not found: the curvature of ln Sigma against ln Gamma "
                        "does not change sign over nu = 0.62 .. 0.64: nu_c lies above the grid; "
                        "left out, lacking a usable point in the window: nu = 0.645, 0.65, "
                        "0.655, 0.66, 0.665, 0.67 (Gamma = 1e-05) |"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("≈ 0.9 at two ν near ν_c: not compared (no ν_c in this window, so fitted "
                        "on every ν)"),
              std::string::npos)
        << text;
}

TEST(ReportCommand, DirectRunsGetTheirCsvAndTheFrictionFigure) {
    const fs::path out = freshDir("report-mixed");
    const Outcome o = runJamsweep("report " + mixedDatabase().string() + " --out " + out.string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    ASSERT_TRUE(fs::exists(out / "linear-direct.csv"));
    EXPECT_TRUE(fs::exists(out / "linear-friction.png"));
    std::ifstream csv(out / "linear-direct.csv");
    std::string line;
    int rows = 0;
    while (std::getline(csv, line))
        ++rows;
    EXPECT_EQ(rows, 1 + 2);
    std::ifstream md(out / "report.md");
    const std::string text((std::istreambuf_iterator<char>(md)), {});
    EXPECT_NE(text.find("Direct constant-pressure runs against the inversion"), std::string::npos)
        << text;
    // The summary table at the top sums the direct comparison up, with the largest difference of
    // sigma/p in value, which the CSV's direct and inverted columns give.
    EXPECT_TRUE(std::regex_search(
        text, std::regex("\\| linear \\| direct constant-pressure runs against the inversion "
                         "\\([0-2] of 2 comparable\\) \\| ")))
        << text;
    {
        std::ifstream again(out / "linear-direct.csv");
        std::getline(again, line); // header
        double largest = -1.0;
        while (std::getline(again, line)) {
            std::vector<std::string> cell;
            std::stringstream fields(line);
            std::string c;
            while (std::getline(fields, c, ','))
                cell.push_back(c);
            ASSERT_GE(cell.size(), 18u) << line;
            if (cell[14] == "1")
                largest =
                    std::max(largest, std::abs(std::stod(cell[10]) / std::stod(cell[17]) - 1));
        }
        std::smatch within;
        if (largest >= 0) {
            ASSERT_TRUE(std::regex_search(text, within,
                                          std::regex("σ/p: χ² = [0-9.]+, largest [0-9.]+σ, in "
                                                     "value within ([0-9.e+-]+)%")))
                << text;
            EXPECT_NEAR(std::stod(within[1]), 100.0 * largest, 0.05 * 100.0 * largest + 1e-9)
                << text;
        } else {
            EXPECT_NE(text.find("none inside the inverted range"), std::string::npos) << text;
        }
    }
    std::ifstream gp(out / "linear-friction.gp");
    const std::string script((std::istreambuf_iterator<char>(gp)), {});
    EXPECT_NE(script.find("linear-direct.csv"), std::string::npos) << script;
    // sigma/p spans less than a decade: its log axis gets labelled tics inside the range (gnuplot
    // alone would label at most one power of ten).
    std::smatch range, tics;
    ASSERT_TRUE(
        std::regex_search(script, range, std::regex("set yrange \\[([0-9.e+-]+):([0-9.e+-]+)\\]")))
        << script;
    const double lo = std::stod(range[1]), hi = std::stod(range[2]);
    ASSERT_LT(hi / lo, 30.0) << script;
    ASSERT_TRUE(std::regex_search(script, tics, std::regex("set ytics \\(([^)]*)\\)"))) << script;
    std::stringstream list(tics[1].str());
    std::string item;
    int labelled = 0;
    while (std::getline(list, item, ',')) {
        const double v = std::stod(item);
        EXPECT_GE(v, lo) << script;
        EXPECT_LE(v, hi) << script;
        ++labelled;
    }
    EXPECT_GE(labelled, 2) << script;
    // The title is a label centred on the canvas, which a long title fits (a plot title would be
    // centred on the plot, narrowed by the key, and cut off).
    EXPECT_NE(script.find("at screen 0.5, screen 0.97 center"), std::string::npos) << script;
    EXPECT_EQ(script.find("set title"), std::string::npos) << script;
}

TEST(AnalysisCommands, AConstantPressureOnlyDatabaseIsReportedNotBroken) {
    const fs::path d = freshDir("cp-only");
    std::ofstream(d / "tiny-pressure.toml") << kTinyPressure;
    ASSERT_EQ(runJamsweep("run " + (d / "tiny-pressure.toml").string() + " --threads 2").exit_code,
              0);
    const std::string db = (d / "tiny-pressure.sqlite").string();
    const Outcome fit = runJamsweep("fit " + db);
    EXPECT_EQ(fit.exit_code, 0) << fit.out;
    EXPECT_NE(fit.out.find("no constant-volume results"), std::string::npos) << fit.out;
    const Outcome inv = runJamsweep("invert " + db);
    EXPECT_EQ(inv.exit_code, 0) << inv.out;
    EXPECT_NE(inv.out.find("no constant-volume results"), std::string::npos) << inv.out;
    const fs::path out = d / "report";
    const Outcome rep = runJamsweep("report " + db + " --out " + out.string());
    EXPECT_EQ(rep.exit_code, 0) << rep.out;
    EXPECT_TRUE(fs::exists(out / "report.md"));
    EXPECT_TRUE(fs::exists(out / "linear-direct.csv"));
    EXPECT_FALSE(fs::exists(out / "linear-sigma-gamma.gp")); // no data, no empty figure
    for (const auto& e : fs::directory_iterator(out)) {
        EXPECT_GT(fs::file_size(e.path()), 0u) << e.path();
        EXPECT_NE(e.path().extension(), ".log") << e.path(); // no gnuplot logs left
    }
}

TEST(AnalysisCommands, ADatabaseNamedTwiceCountsOnce) {
    const std::string db = syntheticDatabase().string();
    const Outcome once = runJamsweep("fit --json " + db);
    const Outcome twice = runJamsweep("fit --json " + db + " --db " + db);
    ASSERT_EQ(once.exit_code, 0) << once.out;
    EXPECT_EQ(twice.out, once.out);
}

// A campaign file with --db, as `run FILE --db DB` made it: that campaign's results in DB (as for
// query and status), not the file's default database, which does not exist.
TEST(AnalysisCommands, ACampaignFileWithDbReadsItsCampaignInThatDatabase) {
    const fs::path d = freshDir("file-with-db");
    std::ofstream(d / "tiny.toml") << kTiny;
    std::ofstream(d / "tiny-pressure.toml") << kTinyPressure;
    const std::string mixed = mixedDatabase().string(), file = (d / "tiny.toml").string();
    const Outcome via_file = runJamsweep("fit --json " + file + " --db " + mixed);
    ASSERT_EQ(via_file.exit_code, 0) << via_file.out;
    EXPECT_EQ(via_file.out, runJamsweep("fit --json " + mixed + " --campaign tiny").out);
    const Outcome inverted = runJamsweep("invert --format json " + file + " --db " + mixed);
    ASSERT_EQ(inverted.exit_code, 0) << inverted.out;
    EXPECT_EQ(inverted.out, runJamsweep("invert --format json " + mixed + " --campaign tiny").out);
    EXPECT_NE(inverted.out, runJamsweep("invert --format json " + mixed).out)
        << "the whole database has the direct runs of tiny-pressure too";
    const Outcome topup =
        runJamsweep("topup " + file + " --db " + mixed + " --out " + (d / "t.toml").string());
    EXPECT_EQ(topup.exit_code, 0) << topup.out;
    const std::pair<std::string, const char*> bad[] = {
        {"fit " + file + " --db " + mixed + " --db " + mixed, "--db is its database: give one"},
        {"fit " + file + " " + (d / "tiny-pressure.toml").string() + " --db " + mixed,
         "give one campaign file"},
        {"fit " + file + " --db " + mixed + " --campaign tiny-pressure",
         "tiny-pressure is not the campaign of"},
        {"fit " + file + " " + mixed + " --db " + mixed, "reads that campaign from the --db"}};
    for (const auto& [args, message] : bad) {
        const Outcome o = runJamsweep(args);
        EXPECT_EQ(o.exit_code, 2) << args << ": " << o.out;
        EXPECT_NE(o.out.find(message), std::string::npos) << args << ": " << o.out;
    }
}

// --law keeps one contact law's results: fit, invert and report analyse each law the databases
// hold unless told; a law they do not hold, or no law at all, is refused in one line.
TEST(AnalysisCommands, LawSelectsOneContactLawsResults) {
    const fs::path path = freshDir("two-laws") / "two.sqlite";
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(path);
        addSyntheticCampaign(store, "springs", jamsweep::ContactLawKind::Linear);
        addSyntheticCampaign(store, "hertzian", jamsweep::ContactLawKind::Hertz);
    }
    const std::string db = path.string();
    const Outcome both = runJamsweep("fit " + db);
    ASSERT_EQ(both.exit_code, 0) << both.out;
    EXPECT_EQ(both.out.rfind("hertz, N = 1728", 0), 0u) << both.out;
    EXPECT_NE(both.out.find("\nlinear, N = 1728"), std::string::npos) << both.out;
    const Outcome linear = runJamsweep("fit " + db + " --law linear");
    ASSERT_EQ(linear.exit_code, 0) << linear.out;
    EXPECT_EQ(linear.out.find("hertz"), std::string::npos) << linear.out;
    // The same linear model as without --law: its block of the two-law output, word for word.
    EXPECT_NE(both.out.find(linear.out), std::string::npos) << linear.out;
    EXPECT_EQ(runJamsweep("fit " + db + " --campaign springs --law linear").out, linear.out);
    const Outcome hertz = runJamsweep("invert " + db + " --law hertz --format json");
    ASSERT_EQ(hertz.exit_code, 0) << hertz.out;
    EXPECT_EQ(hertz.out.find("\"linear\""), std::string::npos) << hertz.out;
    EXPECT_NE(hertz.out.find("\"hertz\""), std::string::npos) << hertz.out;
    const fs::path out = freshDir("two-laws-report");
    const Outcome report = runJamsweep("report " + db + " --law hertz --out " + out.string() +
                                       " --gnuplot /bin/false");
    EXPECT_TRUE(fs::exists(out / "hertz-flow-curves.csv")) << report.out;
    EXPECT_FALSE(fs::exists(out / "linear-flow-curves.csv")) << report.out;
    const std::pair<std::string, std::string> refused[] = {
        {"fit " + syntheticDatabase().string() + " --law hertz",
         "law: " + syntheticDatabase().string() +
             " holds no finished results of the hertz law (it holds linear)"},
        {"fit " + db + " --campaign springs --law hertz",
         "holds no finished results of the hertz law in campaign springs (it holds linear there)"},
        {"invert " + db + " --law hooke", "unknown contact law 'hooke'"},
        {"report " + db + " --law hooke --out " + out.string(), "unknown contact law 'hooke'"},
    };
    for (const auto& [args, word] : refused)
        EXPECT_TRUE(isRefusal(runJamsweep(args), 2, word)) << args;
}

TEST(TopUpCommand, WritesACampaignOfNewSeedsThatRunsAndCombines) {
    // The tiny campaign's runs are short: at a 0.1% target every point is above it. One new run
    // per point (seed 2, tiny ran seed 1), then a second plan over both databases takes seed 3.
    const fs::path d = freshDir("topup");
    const std::string tiny = tinyDatabase().string();
    const Outcome plan = runJamsweep("topup " + tiny + " --target 0.001 --max-new 1 --out " +
                                     (d / "more.toml").string());
    ASSERT_EQ(plan.exit_code, 0) << plan.out;
    EXPECT_NE(plan.out.find("9 of 9 state points above 0.1%"), std::string::npos) << plan.out;
    EXPECT_NE(plan.out.find("wrote " + (d / "more.toml").string() + ": 9 new runs"),
              std::string::npos)
        << plan.out;
    const std::string text = jamsweep::test::slurp(d / "more.toml");
    EXPECT_EQ(std::count(text.begin(), text.end(), '{'), 9) << text;
    EXPECT_EQ(text.find("seeds = [1"), std::string::npos) << text;
    EXPECT_NE(text.find("{ nu = 0.64, gamma = 0.1, seeds = [2] }"), std::string::npos) << text;
    EXPECT_NE(text.find("equilibrate_strain = 0.3\nproduction_strain = 0.8\n"), std::string::npos)
        << text;
    const Outcome ran = runJamsweep("run " + (d / "more.toml").string() + " --threads 2");
    ASSERT_EQ(ran.exit_code, 0) << ran.out;
    EXPECT_NE(ran.out.find("9 tasks, 0 done"), std::string::npos) << ran.out;

    const Outcome again =
        runJamsweep("topup " + tiny + " " + (d / "more.sqlite").string() +
                    " --target 0.001 --max-new 1 --out " + (d / "again.toml").string());
    ASSERT_EQ(again.exit_code, 0) << again.out;
    EXPECT_NE(again.out.find(", 2 runs -> 3 in all (+1)"), std::string::npos) << again.out;
    const std::string text2 = jamsweep::test::slurp(d / "again.toml");
    EXPECT_NE(text2.find("{ nu = 0.64, gamma = 0.1, seeds = [3] }"), std::string::npos) << text2;

    // Never over an existing file, and a bad target writes nothing.
    const Outcome over =
        runJamsweep("topup " + tiny + " --target 0.001 --out " + (d / "more.toml").string());
    EXPECT_EQ(over.exit_code, 2) << over.out;
    EXPECT_NE(over.out.find("exists"), std::string::npos) << over.out;
    EXPECT_EQ(jamsweep::test::slurp(d / "more.toml"), text);
    const Outcome bad =
        runJamsweep("topup " + tiny + " --target 3 --out " + (d / "bad.toml").string());
    EXPECT_EQ(bad.exit_code, 2) << bad.out;
    EXPECT_EQ(jamsweep::test::lineCount(bad.out), 1) << bad.out;
    EXPECT_FALSE(fs::exists(d / "bad.toml"));
    // A generous target: nothing to do, and no file.
    const Outcome none =
        runJamsweep("topup " + tiny + " --target 0.9 --out " + (d / "none.toml").string());
    EXPECT_EQ(none.exit_code, 0) << none.out;
    EXPECT_NE(none.out.find("nothing to top up"), std::string::npos) << none.out;
    EXPECT_FALSE(fs::exists(d / "none.toml"));
}

TEST(ReportCommand, EveryWindowOfExactPowerLawsGivesTheSameAnswers) {
    // The synthetic flow curves are exact power laws at nu_c and bend by the same curvature in
    // every window, so each two-decade window, 1e-5 .. 1e-3 up to 1e-2 .. 1e-1 (seven: the next
    // would hold two Gamma), must give nu_c, alpha and beta exactly.
    const fs::path out = freshDir("windows");
    const Outcome o =
        runJamsweep("report --db " + syntheticDatabase().string() + " --out " + out.string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    std::ifstream csv(out / "linear-windows.csv");
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line.rfind("gamma_min,gamma_max,nu_c,nu_c_err,", 0), 0u) << line;
    const jamsweep::test::SyntheticModel m;
    std::vector<double> starts;
    double last_max = 0.0;
    while (std::getline(csv, line)) {
        std::vector<std::string> cells;
        std::stringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');)
            cells.push_back(cell);
        ASSERT_GE(cells.size(), 14u) << line;
        starts.push_back(std::stod(cells[0]));
        last_max = std::stod(cells[1]);
        EXPECT_NEAR(std::stod(cells[2]), m.nu_c, 1e-9) << line;
        EXPECT_NEAR(std::stod(cells[8]), m.alpha, 1e-9) << line;
        EXPECT_NEAR(std::stod(cells[10]), m.beta, 1e-9) << line;
        EXPECT_NEAR(std::stod(cells[12]), 0.2, 1e-9) << line;
    }
    ASSERT_EQ(starts.size(), 7u);
    EXPECT_NEAR(starts.front(), 1e-5, 1e-18);
    EXPECT_NEAR(starts.back(), 1e-2, 1e-15);
    EXPECT_NEAR(last_max, 0.1, 1e-12); // clipped to the largest Gamma measured
    const std::string md = jamsweep::test::slurp(out / "report.md");
    EXPECT_NE(md.find("| 1e-05 … 0.001 | 0.6437"), std::string::npos) << md;
    // The summary at the top comes before the model's section and has its exponents.
    const std::size_t summary = md.find("## The paper against jamsweep");
    ASSERT_NE(summary, std::string::npos) << md;
    EXPECT_LT(summary, md.find("## linear, N = 1728"));
    EXPECT_NE(md.find("| linear | α (Σ ∝ Γ^α at ν_c) | 0.7143 ± "), std::string::npos) << md;
    EXPECT_NE(md.find("| linear | φ = 2(α − β)/(2 − β) | 0.2000 ± "), std::string::npos) << md;
}
