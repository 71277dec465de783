// Campaign files: valid ones parse to the intended grid, and every kind of bad one is refused with
// one line that names the key (and its line).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "sweep/Campaign.hpp"

using namespace jamsweep;

namespace {

// Line numbers below refer to this text.
constexpr std::string_view kBase = R"([campaign]
name = "t"
[model]
law = "linear"
n = 1728
eta = 1.0
[run]
dt = 0.05
equilibrate_strain = 2.0
production_strain = 5.0
seeds = [1, 2]
[grid]
nu = [0.62, 0.64]
gamma = [1e-1, 1e-2]
)";

// kBase with the line that starts with `prefix` replaced (an empty replacement deletes it).
std::string edit(std::string_view prefix, const std::string& replacement,
                 std::string_view base = kBase) {
    std::istringstream in{std::string(base)};
    std::string out, line;
    bool found = false;
    while (std::getline(in, line)) {
        if (!found && line.rfind(prefix, 0) == 0) {
            found = true;
            if (replacement.empty()) continue;
            line = replacement;
        }
        out += line + "\n";
    }
    EXPECT_TRUE(found) << "no line starts with " << prefix;
    return out;
}

// The message of the refusal of `text` ("" if it was accepted), checked for form.
std::string rejection(const std::string& text) {
    try {
        parseCampaign(text, "t.toml");
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(e.code(), ErrorCode::InvalidInput) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        EXPECT_EQ(message.find('\r'), std::string::npos) << message;
        EXPECT_EQ(message.rfind("t.toml", 0), 0u) << message;
        return message;
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return "";
}

// Refused with "t.toml:<line>: <key>: ..." (line 0: no line number in the message).
void expectRefused(const std::string& text, const std::string& key, unsigned line,
                   const std::string& detail = "") {
    const std::string message = rejection(text);
    const std::string head =
        "t.toml" + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + key + ": ";
    EXPECT_EQ(message.rfind(head, 0), 0u) << "expected '" << head << "...', got: " << message;
    if (!detail.empty()) {
        EXPECT_NE(message.find(detail), std::string::npos) << message;
    }
}

std::string readFile(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::filesystem::path kCampaigns = JAMSWEEP_CAMPAIGNS_DIR;

} // namespace

TEST(Campaign, ParsesTheListForm) {
    const Campaign c = parseCampaign(kBase, "t.toml");
    EXPECT_EQ(c.name, "t");
    EXPECT_EQ(c.description, "");
    EXPECT_TRUE(c.path.empty());
    EXPECT_EQ(c.text, kBase);
    EXPECT_EQ(c.model_run.law, ContactLawKind::Linear);
    EXPECT_EQ(c.model_run.n, 1728u);
    EXPECT_EQ(c.model_run.eta, 1.0);
    ASSERT_TRUE(c.model_run.dt.has_value());
    EXPECT_EQ(*c.model_run.dt, 0.05);
    EXPECT_EQ(c.model_run.equilibrate_strain, 2.0);
    EXPECT_EQ(c.model_run.production_strain, 5.0);
    EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{1, 2}));
    EXPECT_EQ(c.nu, (std::vector<double>{0.62, 0.64}));
    EXPECT_EQ(c.gamma, (std::vector<double>{0.1, 0.01}));
}

TEST(Campaign, ReadsEveryKey) {
    const std::string text = R"(
[campaign]
name = "All-keys_2"
description = """two
lines"""
[model]
law = "hertz-relative"
n = 500
eta = 0.5
[run]
dt = 0.02
equilibrate_strain = 1.5
production_strain = 3.5
seeds = [7, 3]
checkpoint_interval_s = 12.5
max_attempts = 5
skin = 0.3
[grid]
nu = [0.6]
gamma = [0.001]
)";
    const Campaign c = parseCampaign(text, "t.toml");
    EXPECT_EQ(c.name, "All-keys_2");
    EXPECT_EQ(c.description, "two\nlines");
    EXPECT_EQ(c.model_run.law, ContactLawKind::HertzRelative);
    EXPECT_EQ(c.model_run.n, 500u);
    EXPECT_EQ(c.model_run.eta, 0.5);
    EXPECT_EQ(c.model_run.dt, 0.02);
    EXPECT_EQ(c.model_run.equilibrate_strain, 1.5);
    EXPECT_EQ(c.model_run.production_strain, 3.5);
    EXPECT_EQ(c.model_run.skin, 0.3);
    EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{7, 3}));
    EXPECT_EQ(c.checkpoint_interval_s, 12.5);
    EXPECT_EQ(c.max_attempts, 5);
    EXPECT_EQ(parseCampaign(edit("law =", "law = \"hertz\""), "t").model_run.law,
              ContactLawKind::Hertz);
}

TEST(Campaign, AppliesDefaults) {
    const std::string text = R"([campaign]
name = "d"
[run]
equilibrate_strain = 2.0
production_strain = 5.0
[grid]
nu = [0.64]
gamma = [0.01]
)";
    const Campaign c = parseCampaign(text, "t.toml");
    const SimulationConfig defaults;
    EXPECT_EQ(c.model_run.law, ContactLawKind::Linear);
    EXPECT_EQ(c.model_run.n, 1728u);
    EXPECT_EQ(c.model_run.eta, 1.0);
    EXPECT_FALSE(c.model_run.dt.has_value()); // the engine's defaultTimeStep(law)
    EXPECT_EQ(c.model_run.skin, defaults.skin);
    EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{1}));
    EXPECT_EQ(c.checkpoint_interval_s, 60.0);
    EXPECT_EQ(c.max_attempts, 3);
    // An empty [model] table is the same as none.
    EXPECT_EQ(parseCampaign("[model]\n" + text, "t").model_run.n, 1728u);
}

TEST(Campaign, AcceptsIntegersWhereNumbersAreExpected) {
    std::string text = edit("eta =", "eta = 1");
    text = edit("dt =", "", text);
    text = edit("equilibrate_strain =", "equilibrate_strain = 2\ncheckpoint_interval_s = 30", text);
    text = edit("production_strain =", "production_strain = 5\nskin = 1", text);
    text = edit("gamma =", "gamma = { from = 1, to = 0.01, per_decade = 1 }", text);
    const Campaign c = parseCampaign(text, "t.toml");
    EXPECT_EQ(c.model_run.eta, 1.0);
    EXPECT_EQ(c.model_run.equilibrate_strain, 2.0);
    EXPECT_EQ(c.model_run.production_strain, 5.0);
    EXPECT_EQ(c.model_run.skin, 1.0);
    EXPECT_EQ(c.checkpoint_interval_s, 30.0);
    EXPECT_EQ(c.gamma, (std::vector<double>{1.0, 0.1, 0.01}));
}

TEST(Campaign, ExpandsLinearRangesInclusively) {
    auto nuOf = [](const std::string& nu_line) {
        return parseCampaign(edit("nu =", nu_line), "t.toml").nu;
    };
    EXPECT_EQ(nuOf("nu = { from = 0.62, to = 0.66, step = 0.01 }"),
              (std::vector<double>{0.62, 0.63, 0.64, 0.65, 0.66}));
    // 0.1 + 0.2 is not 0.3 in binary, yet the end is included and exact.
    EXPECT_EQ(nuOf("nu = { from = 0.1, to = 0.3, step = 0.1 }"),
              (std::vector<double>{0.1, 0.2, 0.3}));
    // An end that is not on the grid is not reached.
    EXPECT_EQ(nuOf("nu = { from = 0.62, to = 0.665, step = 0.01 }"),
              (std::vector<double>{0.62, 0.63, 0.64, 0.65, 0.66}));
    EXPECT_EQ(nuOf("nu = { from = 0.64, to = 0.64, step = 0.01 }"), (std::vector<double>{0.64}));
    // A sub-table works as well as an inline table.
    const std::string sub_table =
        edit("nu =", "", edit("[grid]", "[grid.nu]\nfrom = 0.6\nto = 0.61\nstep = 0.005\n[grid]"));
    EXPECT_EQ(parseCampaign(sub_table, "t").nu, (std::vector<double>{0.6, 0.605, 0.61}));
}

TEST(Campaign, ExpandsLogRangesWithExactDecades) {
    auto gammaOf = [](const std::string& gamma_line) {
        return parseCampaign(edit("gamma =", gamma_line), "t.toml").gamma;
    };
    const std::vector<double> down = {1e-1, std::pow(10.0, -1.5), 1e-2, std::pow(10.0, -2.5), 1e-3};
    EXPECT_EQ(gammaOf("gamma = { from = 1e-1, to = 1e-3, per_decade = 2 }"), down);
    const std::vector<double> up(down.rbegin(), down.rend());
    EXPECT_EQ(gammaOf("gamma = { from = 1e-3, to = 1e-1, per_decade = 2 }"), up);
    EXPECT_EQ(gammaOf("gamma = { from = 0.01, to = 0.01, per_decade = 3 }"),
              (std::vector<double>{0.01}));
    // An end between grid values is not reached: 1e-1, 10^-1.5, 1e-2.
    const auto partial = gammaOf("gamma = { from = 1e-1, to = 5e-3, per_decade = 2 }");
    ASSERT_EQ(partial.size(), 3u);
    EXPECT_EQ(partial.back(), 1e-2);
}

TEST(Campaign, ExpandTasksIsNuMajorThenGammaThenSeed) {
    const Campaign c = parseCampaign(edit("nu =", "nu = [0.6, 0.62, 0.64]"), "t.toml");
    const auto tasks = expandTasks(c);
    ASSERT_EQ(tasks.size(), 3u * 2u * 2u);
    std::size_t k = 0;
    for (double nu : c.nu) {
        for (double gamma : c.gamma) {
            for (std::uint64_t seed : c.seeds) {
                EXPECT_EQ(tasks[k].nu, nu) << k;
                EXPECT_EQ(tasks[k].shear_rate, gamma) << k;
                EXPECT_EQ(tasks[k].seed, seed) << k;
                EXPECT_EQ(tasks[k].n, c.model_run.n);
                EXPECT_EQ(tasks[k].dt, c.model_run.dt);
                EXPECT_EQ(tasks[k].production_strain, c.model_run.production_strain);
                ++k;
            }
        }
    }
    EXPECT_EQ(tasks.front().nu, 0.6);
    EXPECT_EQ(tasks[1].seed, 2u);
    EXPECT_EQ(tasks[2].shear_rate, 0.01);
    EXPECT_EQ(tasks[4].nu, 0.62);
}

TEST(Campaign, ExpandTasksValidatesEachTask) {
    Campaign c = parseCampaign(kBase, "t.toml");
    c.nu.push_back(0.9); // not through the parser
    try {
        expandTasks(c);
        ADD_FAILURE() << "accepted nu = 0.9";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
        EXPECT_NE(std::string(e.what()).find("nu must be"), std::string::npos) << e.what();
    }
    c.nu.clear();
    EXPECT_THROW(expandTasks(c), Error);
}

TEST(Campaign, TheRepositoryCampaignsParse) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(kCampaigns))
        if (entry.path().extension() == ".toml") files.push_back(entry.path().filename());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 12u); // quick, reference, the paper's and their top-ups
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        const auto path = kCampaigns / file;
        const Campaign c = loadCampaign(path);
        EXPECT_EQ(c.path, path);
        EXPECT_EQ(c.text, readFile(path));
        EXPECT_FALSE(expandTasks(c).empty());
    }
}

// The budget quoted in quick.toml: 2e7 particle-steps/s per core, 2 cores, under ~8 minutes.
TEST(Campaign, QuickFitsItsBudget) {
    const Campaign c = loadCampaign(kCampaigns / "quick.toml");
    EXPECT_EQ(c.name, "quick");
    EXPECT_GE(c.nu.size(), 5u);
    EXPECT_LE(c.nu.front(), 0.62);
    EXPECT_GE(c.nu.back(), 0.66);
    const auto [lo, hi] = std::minmax_element(c.gamma.begin(), c.gamma.end());
    EXPECT_GE(std::log10(*hi / *lo), 2.0 - 1e-9);
    double particle_steps = 0.0;
    for (const SimulationConfig& t : expandTasks(c))
        particle_steps += static_cast<double>(t.n) *
                          static_cast<double>(equilibrationSteps(t) + productionSteps(t));
    const double seconds = particle_steps / 2e7 / 2.0;
    EXPECT_LE(seconds, 8.0 * 60.0);
    std::cout << "quick.toml: " << expandTasks(c).size() << " tasks, " << particle_steps
              << " particle-steps, about " << seconds << " s on 2 cores\n";
}

TEST(Campaign, MissingFileIsRefusedNamingIt) {
    const auto path = kCampaigns / "no-such-campaign.toml";
    try {
        loadCampaign(path);
        ADD_FAILURE() << "loaded a missing file";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::InvalidInput);
        EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
    EXPECT_THROW(loadCampaign(kCampaigns), Error); // a directory
}

TEST(Campaign, RefusesSyntaxErrorsWithTheLine) {
    const std::string message = rejection(edit("n =", "n = = 3"));
    EXPECT_EQ(message.rfind("t.toml:5: ", 0), 0u) << message;
    EXPECT_EQ(rejection(edit("law =", "law = \"linear")).rfind("t.toml:4: ", 0), 0u);
    // A key given twice is a TOML error, not a silent override.
    EXPECT_EQ(rejection(edit("eta =", "eta = 1.0\neta = 2.0")).rfind("t.toml:7: ", 0), 0u);
}

TEST(Campaign, RefusesUnknownKeys) {
    expectRefused(edit("name =", "name = \"t\"\ntitle = \"x\""), "campaign.title", 3, "unknown");
    expectRefused(edit("eta =", "eta = 1.0\nmu = 0.5"), "model.mu", 7);
    expectRefused(edit("dt =", "time_step = 0.05"), "run.time_step", 8);
    expectRefused(edit("gamma =", "gamma = [0.1]\nphi = [0.6]"), "grid.phi", 15);
    expectRefused(std::string(kBase) + "[output]\ndir = \"x\"\n", "output", 15);
    expectRefused("seed = 3\n" + std::string(kBase), "seed", 1);
    expectRefused(edit("nu =", "nu = { from = 0.62, to = 0.66, stp = 0.01 }"), "grid.nu.stp", 13);
    expectRefused(edit("gamma =", "gamma = { from = 0.1, to = 0.01, step = 0.01 }"),
                  "grid.gamma.step", 14);
}

TEST(Campaign, RefusesWrongTypes) {
    expectRefused(edit("n =", "n = 1728.0"), "model.n", 5, "expected an integer");
    expectRefused(edit("n =", "n = \"1728\""), "model.n", 5);
    expectRefused(edit("law =", "law = 1"), "model.law", 4, "expected a string");
    expectRefused(edit("eta =", "eta = \"1\""), "model.eta", 6, "expected a number");
    expectRefused(edit("eta =", "eta = true"), "model.eta", 6);
    expectRefused(edit("dt =", "dt = [0.05]"), "run.dt", 8);
    expectRefused(edit("seeds =", "seeds = [1, 2.0]"), "run.seeds[1]", 11, "expected an integer");
    expectRefused(edit("seeds =", "seeds = 1"), "run.seeds", 11);
    expectRefused(edit("seeds =", "max_attempts = 2.0"), "run.max_attempts", 11);
    expectRefused(edit("seeds =", "checkpoint_interval_s = \"60\""), "run.checkpoint_interval_s",
                  11);
    expectRefused(edit("name =", "name = 5"), "campaign.name", 2);
    expectRefused(edit("nu =", "nu = 0.62"), "grid.nu", 13, "expected a list");
    expectRefused(edit("nu =", "nu = [0.62, \"0.63\"]"), "grid.nu[1]", 13);
    expectRefused(edit("gamma =", "gamma = { from = 0.1, to = 0.01, per_decade = 2.0 }"),
                  "grid.gamma.per_decade", 14, "expected an integer");
    expectRefused(edit("nu =", "nu = { from = \"a\", to = 0.66, step = 0.01 }"), "grid.nu.from",
                  13);
    const std::string no_model =
        edit("[model]", "", edit("law =", "", edit("n =", "", edit("eta =", ""))));
    expectRefused("model = 3\n" + no_model, "model", 1, "expected a table");
    expectRefused(edit("[grid]", "[[grid]]"), "grid", 12, "expected a table");
}

TEST(Campaign, RefusesOutOfRangeValues) {
    expectRefused(edit("nu =", "nu = [0.62, 0]"), "grid.nu[1]", 13, "nu must be");
    expectRefused(edit("nu =", "nu = [-0.1]"), "grid.nu[0]", 13);
    expectRefused(edit("nu =", "nu = [0.62, 0.64, 0.75]"), "grid.nu[2]", 13);
    expectRefused(edit("nu =", "nu = [nan]"), "grid.nu[0]", 13, "finite");
    expectRefused(edit("nu =", "nu = { from = 0.66, to = 0.72, step = 0.01 }"), "grid.nu.to", 13,
                  "got 0.71");
    expectRefused(edit("nu =", "nu = { from = 0, to = 0.66, step = 0.01 }"), "grid.nu.from", 13);
    expectRefused(edit("nu =", "nu = { from = 0.62, to = 0.66, step = 0 }"), "grid.nu.step", 13);
    expectRefused(edit("nu =", "nu = { from = 0.1, to = 0.7, step = 1e-8 }"), "grid.nu.step", 13,
                  "more than");
    expectRefused(edit("gamma =", "gamma = [0.1, 0]"), "grid.gamma[1]", 14, "gamma must be");
    expectRefused(edit("gamma =", "gamma = [-1e-3]"), "grid.gamma[0]", 14);
    expectRefused(edit("gamma =", "gamma = [inf]"), "grid.gamma[0]", 14);
    expectRefused(edit("gamma =", "gamma = { from = 0, to = 0.01, per_decade = 2 }"),
                  "grid.gamma.from", 14);
    expectRefused(edit("gamma =", "gamma = { from = 0.1, to = -0.01, per_decade = 2 }"),
                  "grid.gamma.to", 14);
    expectRefused(edit("gamma =", "gamma = { from = 0.1, to = 0.01, per_decade = 0 }"),
                  "grid.gamma.per_decade", 14);
    expectRefused(edit("n =", "n = 1730"), "model.n", 5, "multiple of 4");
    expectRefused(edit("n =", "n = 0"), "model.n", 5);
    expectRefused(edit("n =", "n = -4"), "model.n", 5);
    expectRefused(edit("n =", "n = 8"), "model.n", 5, "too small"); // the engine's box check
    expectRefused(edit("law =", "law = \"hooke\""), "model.law", 4, "unknown contact law");
    expectRefused(edit("eta =", "eta = -1.0"), "model.eta", 6);
    expectRefused(edit("dt =", "dt = 0"), "run.dt", 8, "> 0");
    expectRefused(edit("dt =", "dt = -0.01"), "run.dt", 8);
    expectRefused(edit("dt =", "dt = 1.0"), "run.dt", 8, "stability limit"); // the engine's check
    expectRefused(edit("equilibrate_strain =", "equilibrate_strain = -1.0"),
                  "run.equilibrate_strain", 9);
    expectRefused(edit("production_strain =", "production_strain = -1.0"), "run.production_strain",
                  10);
    expectRefused(edit("production_strain =", "production_strain = 0"), "run.production_strain",
                  10);
    // Fewer than 64 samples at gamma = 0.1: the engine's check, reported against the key.
    expectRefused(edit("production_strain =", "production_strain = 0.1"), "run.production_strain",
                  10, "too short");
    expectRefused(edit("seeds =", "seeds = [1, 0]"), "run.seeds[1]", 11, "positive");
    expectRefused(edit("seeds =", "seeds = [1, -2]"), "run.seeds[1]", 11);
    expectRefused(edit("seeds =", "seeds = [3, 1, 3]"), "run.seeds[2]", 11, "duplicate");
    expectRefused(edit("seeds =", "checkpoint_interval_s = 0"), "run.checkpoint_interval_s", 11);
    expectRefused(edit("seeds =", "max_attempts = 0"), "run.max_attempts", 11);
    expectRefused(edit("seeds =", "skin = 0"), "run.skin", 11);
    expectRefused(edit("seeds =", "skin = 2.0"), "run.skin", 11); // the engine's upper limit
    expectRefused(edit("nu =", "nu = [0.62, 0.62]"), "grid.nu[1]", 13, "duplicate");
    // Alike to the 12 digits a task is keyed by: one task, so refused as well.
    expectRefused(edit("nu =", "nu = [0.62, 0.620000000000001]"), "grid.nu[1]", 13,
                  "duplicate of grid.nu[0] = 0.62 to the 12 significant digits");
}

TEST(Campaign, RefusesAnEmptyGrid) {
    expectRefused(edit("nu =", "nu = []"), "grid.nu", 13, "empty");
    expectRefused(edit("gamma =", "gamma = []"), "grid.gamma", 14, "empty");
    expectRefused(edit("seeds =", "seeds = []"), "run.seeds", 11, "empty");
    expectRefused(edit("nu =", "nu = { from = 0.66, to = 0.62, step = 0.01 }"), "grid.nu", 13,
                  "empty");
}

TEST(Campaign, RefusesMissingRequiredKeys) {
    expectRefused(edit("name =", ""), "campaign.name", 1, "missing");
    expectRefused(edit("equilibrate_strain =", ""), "run.equilibrate_strain", 7, "missing");
    expectRefused(edit("production_strain =", ""), "run.production_strain", 7);
    expectRefused(edit("nu =", ""), "grid.nu", 12, "missing");
    expectRefused(edit("gamma =", ""), "grid.gamma", 12);
    expectRefused(edit("nu =", "nu = { from = 0.62, to = 0.66 }"), "grid.nu.step", 13);
    expectRefused(edit("gamma =", "gamma = { to = 0.01, per_decade = 2 }"), "grid.gamma.from", 14);
    expectRefused(edit("[campaign]", "", edit("name =", "")), "campaign", 0, "missing");
    expectRefused(R"([campaign]
name = "t"
[grid]
nu = [0.6]
gamma = [0.1]
)",
                  "run", 0, "missing");
    expectRefused(R"([campaign]
name = "t"
[run]
equilibrate_strain = 1.0
production_strain = 5.0
)",
                  "grid", 0, "missing");
    expectRefused("", "campaign", 0);
}

TEST(Campaign, RefusesBadNames) {
    expectRefused(edit("name =", "name = \"has space\""), "campaign.name", 2);
    expectRefused(edit("name =", "name = \"\""), "campaign.name", 2);
    expectRefused(edit("name =", "name = \"a/b\""), "campaign.name", 2);
    expectRefused(edit("name =", "name = \"" + std::string(65, 'x') + "\""), "campaign.name", 2);
    // Control characters in the echoed value cannot break the one-line message.
    expectRefused(edit("name =", "name = \"a\\nb\""), "campaign.name", 2);
    EXPECT_NO_THROW(parseCampaign(edit("name =", "name = \"" + std::string(64, 'x') + "\""), "t"));
}

namespace {

// A constant-pressure campaign; line numbers below refer to this text.
constexpr std::string_view kConstantPressure = R"([campaign]
name = "cp"
[run]
ensemble = "constant-pressure"
equilibrate_strain = 2.0
production_strain = 5.0
barostat_strain = 0.25
initial_nu = 0.62
[grid]
pi = [0.01, 0.02]
gamma = [1e-1, 1e-2]
)";

} // namespace

TEST(Campaign, ParsesAConstantPressureGrid) {
    const Campaign c = parseCampaign(kConstantPressure, "t.toml");
    EXPECT_EQ(c.model_run.ensemble, Ensemble::ConstantPressure);
    EXPECT_EQ(c.model_run.barostat_strain, 0.25);
    EXPECT_EQ(c.model_run.nu, 0.62);
    EXPECT_TRUE(c.nu.empty());
    EXPECT_EQ(c.pi, (std::vector<double>{0.01, 0.02}));
    const std::vector<SimulationConfig> tasks = expandTasks(c);
    ASSERT_EQ(tasks.size(), 4u);
    EXPECT_EQ(tasks[1].pi_target, 0.01);
    EXPECT_EQ(tasks[1].shear_rate, 0.01);
    EXPECT_EQ(tasks[2].pi_target, 0.02);
    EXPECT_EQ(tasks[2].nu, 0.62) << "nu is the starting volume fraction";
    EXPECT_EQ(tasks[2].ensemble, Ensemble::ConstantPressure);
    // defaults, and a range of pressures either way
    const Campaign d = parseCampaign(
        edit("initial_nu", "", edit("barostat_strain", "", kConstantPressure)), "t.toml");
    EXPECT_EQ(d.model_run.barostat_strain, kDefaultBarostatStrain);
    EXPECT_EQ(d.model_run.nu, kDefaultInitialVolumeFraction);
    EXPECT_EQ(parseCampaign(
                  edit("pi =", "pi = { from = 0.01, to = 0.03, step = 0.01 }", kConstantPressure),
                  "t.toml")
                  .pi,
              (std::vector<double>{0.01, 0.02, 0.03}));
    EXPECT_EQ(parseCampaign(edit("pi =", "pi = { from = 1e-3, to = 1e-1, per_decade = 1 }",
                                 kConstantPressure),
                            "t.toml")
                  .pi,
              (std::vector<double>{1e-3, 1e-2, 1e-1}));
    // constant volume is the default and may be named
    EXPECT_EQ(parseCampaign(edit("seeds =", "ensemble = \"constant-volume\""), "t.toml")
                  .model_run.ensemble,
              Ensemble::ConstantVolume);
}

TEST(Campaign, RefusesBadConstantPressureInput) {
    const std::string_view cp = kConstantPressure;
    expectRefused(edit("pi =", "pi = [0.01, 0]", cp), "grid.pi[1]", 10, "pi must be > 0, got 0");
    expectRefused(edit("pi =", "pi = [-0.02]", cp), "grid.pi[0]", 10, "pi must be > 0");
    expectRefused(edit("pi =", "pi = { from = 0, to = 0.02, step = 0.01 }", cp), "grid.pi.from", 10,
                  "pi must be > 0");
    expectRefused(edit("pi =", "pi = [0.01, 0.01]", cp), "grid.pi[1]", 10, "duplicate");
    expectRefused(edit("pi =", "pi = []", cp), "grid.pi", 10, "empty");
    // both axes, or the wrong one for the ensemble
    expectRefused(edit("gamma =", "nu = [0.64]\ngamma = [1e-2]", cp), "grid.pi", 10, "not both");
    expectRefused(edit("nu =", "pi = [0.02]"), "grid.pi", 13, "constant-pressure");
    expectRefused(edit("pi =", "nu = [0.64]", cp), "grid.nu", 10, "sweeps pi");
    expectRefused(edit("pi =", "", cp), "grid.pi", 9, "missing required key");
    expectRefused(edit("nu =", ""), "grid.nu", 12, "missing required key");
    // the ensemble's name and its own keys
    expectRefused(edit("ensemble =", "ensemble = \"isobaric\"", cp), "run.ensemble", 4,
                  "unknown ensemble 'isobaric' (expected constant-volume or constant-pressure)");
    expectRefused(edit("ensemble =", "ensemble = 1", cp), "run.ensemble", 4, "expected a string");
    expectRefused(edit("ensemble =", "", cp), "run.barostat_strain", 6, "only for ensemble");
    expectRefused(edit("ensemble =", "", edit("barostat_strain", "", edit("initial_nu", "", cp))),
                  "grid.pi", 7, "constant-pressure");
    expectRefused(edit("seeds =", "barostat_strain = 0.5"), "run.barostat_strain", 11,
                  "only for ensemble");
    expectRefused(edit("barostat_strain =", "barostat_strain = 0", cp), "run.barostat_strain", 7,
                  "> 0");
    expectRefused(edit("initial_nu =", "initial_nu = 0.8", cp), "run.initial_nu", 8);
}

// Explicit points, for topping up chosen state points with more seeds: each point with its own
// seeds or the campaign's, expanded in file order.
TEST(Campaign, ParsesExplicitPointsWithTheirOwnSeeds) {
    const std::string text =
        edit("gamma =", "",
             edit("nu =", "points = [{ nu = 0.63, gamma = 3e-5, seeds = [3, 4] }, "
                          "{ nu = 0.64, gamma = 1e-2 }]"));
    const Campaign c = parseCampaign(text, "t.toml");
    EXPECT_TRUE(c.nu.empty());
    EXPECT_TRUE(c.gamma.empty());
    ASSERT_EQ(c.points.size(), 2u);
    EXPECT_EQ(c.points[0].seeds, (std::vector<std::uint64_t>{3, 4}));
    EXPECT_TRUE(c.points[1].seeds.empty());
    const auto tasks = expandTasks(c);
    ASSERT_EQ(tasks.size(), 4u);
    const double nu[] = {0.63, 0.63, 0.64, 0.64}, gamma[] = {3e-5, 3e-5, 1e-2, 1e-2};
    const std::uint64_t seed[] = {3, 4, 1, 2};
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(tasks[i].nu, nu[i]) << i;
        EXPECT_EQ(tasks[i].shear_rate, gamma[i]) << i;
        EXPECT_EQ(tasks[i].seed, seed[i]) << i;
        EXPECT_EQ(tasks[i].production_strain, 5.0);
    }
    // The array-of-tables spelling is the same thing.
    const std::string tables =
        edit("nu =",
             "[[grid.points]]\nnu = 0.63\ngamma = 3e-5\nseeds = [3, 4]\n[[grid.points]]\n"
             "nu = 0.64\ngamma = 1e-2",
             edit("gamma =", ""));
    const auto same = expandTasks(parseCampaign(tables, "t.toml"));
    ASSERT_EQ(same.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i)
        EXPECT_EQ(same[i].seed, seed[i]);
}

TEST(Campaign, ParsesExplicitConstantPressurePoints) {
    const std::string text = edit(
        "gamma =", "", edit("pi =", "points = [{ pi = 0.02, gamma = 1e-2 }]", kConstantPressure));
    const auto tasks = expandTasks(parseCampaign(text, "t.toml"));
    ASSERT_EQ(tasks.size(), 1u);
    EXPECT_EQ(tasks[0].pi_target, 0.02);
    EXPECT_EQ(tasks[0].shear_rate, 1e-2);
    EXPECT_EQ(tasks[0].ensemble, Ensemble::ConstantPressure);
}

TEST(Campaign, RefusesBadExplicitPoints) {
    auto points = [](const std::string& list) {
        return edit("gamma =", "", edit("nu =", "points = " + list));
    };
    expectRefused(edit("nu =", "points = [{ nu = 0.63, gamma = 1e-2 }]"), "grid.points", 13,
                  "not both");
    expectRefused(points("[]"), "grid.points", 13, "empty");
    expectRefused(points("1"), "grid.points", 13, "expected a list of tables");
    expectRefused(points("[1]"), "grid.points[0]", 13, "expected a table");
    expectRefused(points("[{ nu = 0.63 }]"), "grid.points[0].gamma", 13, "missing required key");
    expectRefused(points("[{ gamma = 1e-2 }]"), "grid.points[0].nu", 13, "missing required key");
    expectRefused(points("[{ nu = 0.63, gamma = 1e-2, seed = 3 }]"), "grid.points[0].seed", 13);
    expectRefused(points("[{ nu = 0.9, gamma = 1e-2 }]"), "grid.points[0].nu", 13, "nu must be in");
    expectRefused(points("[{ nu = 0.63, gamma = 0 }]"), "grid.points[0].gamma", 13, "> 0");
    expectRefused(points("[{ pi = 0.01, gamma = 1e-2 }]"), "grid.points[0].pi", 13,
                  "constant-pressure");
    expectRefused(points("[{ nu = 0.63, gamma = 1e-2, seeds = [0] }]"), "grid.points[0].seeds[0]",
                  13, "positive integer");
    expectRefused(points("[{ nu = 0.63, gamma = 1e-2, seeds = [2, 2] }]"),
                  "grid.points[0].seeds[1]", 13, "duplicate");
    // the same task twice, here through the campaign's seeds 1 and 2
    expectRefused(points("[{ nu = 0.63, gamma = 1e-2 }, { nu = 0.63, gamma = 1e-2, seeds = [2] }]"),
                  "grid.points[1]", 13, "repeats grid.points[0]");
    // alike to 12 digits: one task, so a repeat too
    expectRefused(points("[{ nu = 0.63, gamma = 1e-2, seeds = [1] }, { nu = 0.630000000000001, "
                         "gamma = 1e-2, seeds = [1] }]"),
                  "grid.points[1]", 13, "to the 12 significant digits");
    // the engine's own check names the point
    expectRefused(points("[{ nu = 0.63, gamma = 1e-2 }, { nu = 0.63, gamma = 1e-14 }]"),
                  "grid.points[1]", 13, "the run would take");
    expectRefused(edit("gamma =", "",
                       edit("pi =", "points = [{ nu = 0.63, gamma = 1e-2 }]", kConstantPressure)),
                  "grid.points[0].nu", 10, "give pi, not nu");
}
