// The `jamsweep simulate` command as a user runs it: JSON keys, digits, and bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>
#include <utility>

#include "Refusal.hpp"
#include "RunBinary.hpp"

using jamsweep::test::isRefusal;
using jamsweep::test::lineCount;
using jamsweep::test::Outcome;
using jamsweep::test::runJamsweep;

TEST(SimulateCommand, JsonHasTheDocumentedKeysAndFullPrecision) {
    const Outcome o = runJamsweep("simulate --nu 0.62 --gamma 0.05 --n 256 --prod-strain 2 --json");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_EQ(lineCount(o.out), 1);
    // Every observable with its error (elastic_energy had none), as the text output gives them.
    for (const std::string observable : {"sigma", "pi", "temperature", "coordination", "pressure",
                                         "n1", "n2", "dissipation", "elastic_energy"})
        for (const std::string& key : {observable, observable + "_err"})
            EXPECT_NE(o.out.find("\"" + key + "\": "), std::string::npos) << key << ": " << o.out;
    for (const char* key : {"sigma_pi_corr", "strain", "steps", "wall_s", "particle_steps_per_s"}) {
        std::string quoted = "\"";
        quoted += key;
        quoted += "\": ";
        EXPECT_NE(o.out.find(quoted), std::string::npos) << key;
    }
    EXPECT_EQ(o.out.find("nan"), std::string::npos);
    // 17 significant digits: sigma is printed as 0.00xxxxxxxxxxxxxxxxx
    const auto pos = o.out.find("\"sigma\": ");
    const std::string value = o.out.substr(pos + 9, o.out.find(',', pos) - pos - 9);
    int digits = 0;
    bool leading = true;
    for (char c : value) {
        if (c >= '1' && c <= '9') leading = false;
        if (!leading && c >= '0' && c <= '9') ++digits;
        if (c == 'e') break;
    }
    EXPECT_GE(digits, 16) << value; // %.17g drops trailing zeros only
}

TEST(SimulateCommand, TextOutputShowsTheMainObservables) {
    const Outcome o = runJamsweep("simulate --nu 0.62 --gamma 0.05 --n 256 --prod-strain 2");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    for (const char* label : {"Sigma", "Pi", "T ", "Z ", "particle-steps/s", "steps"})
        EXPECT_NE(o.out.find(label), std::string::npos) << label;
}

TEST(SimulateCommand, BadInputIsOneLineNamingTheArgumentWithExitCode2) {
    struct Case {
        const char* args;
        const char* names;
    };
    for (const Case c :
         {Case{"--nu 0 --gamma 1e-3", "nu"}, Case{"--nu -0.5 --gamma 1e-3", "nu"},
          Case{"--nu 0.9 --gamma 1e-3", "nu"}, Case{"--nu 0.64 --gamma 0", "gamma"},
          Case{"--nu 0.64 --gamma -1", "gamma"}, Case{"--nu 0.64 --gamma 1e-3 --n 1001", "n must"},
          Case{"--nu 0.64 --gamma 1e-3 --n -4", "n must"},
          Case{"--nu 0.64 --gamma 1e-3 --dt 0", "dt"},
          Case{"--nu 0.64 --gamma 1e-3 --dt -0.1", "dt"},
          Case{"--nu 0.64 --gamma 1e-3 --dt 0.9", "dt"},
          Case{"--nu 0.64 --gamma 1e-3 --law hooke", "law"}, Case{"--nu abc --gamma 1e-3", "--nu"},
          Case{"--gamma 1e-3", "--nu"}, Case{"--nu nan --gamma 1e-3", "nu"}}) {
        const Outcome o = runJamsweep(std::string("simulate ") + c.args);
        EXPECT_TRUE(isRefusal(o, 2, c.names)) << c.args;
        EXPECT_EQ(o.out.rfind("jamsweep: error: ", 0), 0u) << o.out;
    }
}

TEST(SimulateCommand, ConstantPressureJsonAddsTheMeasuredNu) {
    const Outcome o = runJamsweep(
        "simulate --pi 0.02 --gamma 0.05 --n 256 --equil-strain 0.5 --prod-strain 1 --json");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_EQ(lineCount(o.out), 1);
    for (const char* key : {"nu", "nu_err", "sigma", "sigma_err", "pi", "pi_err", "ensemble",
                            "pi_target", "nu_initial", "barostat_strain"}) {
        std::string quoted = "\"";
        quoted += key;
        quoted += "\": ";
        EXPECT_NE(o.out.find(quoted), std::string::npos) << key;
    }
    EXPECT_NE(o.out.find("\"ensemble\": \"constant-pressure\""), std::string::npos) << o.out;
    // nu is measured: not the starting 0.64
    EXPECT_EQ(o.out.find("\"nu\": 0.64,"), std::string::npos) << o.out;
    EXPECT_EQ(o.out.find("nan"), std::string::npos) << o.out;
    // and constant volume has no nu_err
    const Outcome cv =
        runJamsweep("simulate --nu 0.62 --gamma 0.05 --n 256 --prod-strain 1 --json");
    ASSERT_EQ(cv.exit_code, 0) << cv.out;
    EXPECT_EQ(cv.out.find("nu_err"), std::string::npos) << cv.out;
}

TEST(SimulateCommand, BadConstantPressureInputGetsExitCode2) {
    const std::pair<const char*, const char*> cases[] = {
        {"--pi 0 --gamma 1e-2", "pi must be > 0, got 0"},
        {"--pi -0.01 --gamma 1e-2", "pi must be > 0, got -0.01"},
        {"--pi nan --gamma 1e-2", "pi must be > 0, got nan"},
        {"--pi 0.02 --gamma 1e-2 --barostat-strain 0", "barostat-strain must be > 0, got 0"},
        {"--nu 0.64 --gamma 1e-2 --barostat-strain 1", "--barostat-strain needs --pi"}};
    for (const auto& [args, words] : cases) {
        const Outcome o = runJamsweep(std::string("simulate ") + args);
        EXPECT_TRUE(isRefusal(o, 2, words)) << args;
        EXPECT_EQ(o.out.rfind("jamsweep: error: ", 0), 0u) << o.out;
    }
}
