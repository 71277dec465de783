// `jamsweep slurm`: the sbatch script it writes (options, the srun line of the MPI backend, valid
// bash), and its refusals, which write nothing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <utility>

#include "Refusal.hpp"
#include "RunBinary.hpp"

namespace fs = std::filesystem;
using jamsweep::test::runJamsweep;

using jamsweep::test::slurp;

namespace {

const char* kCampaign = R"toml(
[campaign]
name = "slurmy"
[run]
equilibrate_strain = 1.0
production_strain = 2.0
[grid]
nu = [0.62]
gamma = [1e-2]
)toml";

fs::path freshDir(const std::string& name) {
    const fs::path d = jamsweep::test::freshDir("slurm", name);
    std::ofstream(d / "c.toml") << kCampaign;
    return d;
}

} // namespace

TEST(SlurmCommand, WritesAnSbatchScriptThatRunsTheMpiBackend) {
    const fs::path d = freshDir("ok");
    const auto o = runJamsweep("slurm " + (d / "c.toml").string() +
                               " --nodes 16 --time 1-12:00:00 --partition compute --account phys7");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    const fs::path script = d / "slurmy.sbatch";
    ASSERT_TRUE(fs::exists(script)) << o.out;
    EXPECT_NE(o.out.find("sbatch " + script.string()), std::string::npos) << o.out;
    // Watched from the job's first node while it runs (docs/cluster.md), by the binary's path.
    EXPECT_NE(o.out.find("srun --jobid=JOBID --overlap -N1 -n1 -w FIRSTNODE " +
                         jamsweep::test::jamsweepBinary() + " status "),
              std::string::npos)
        << o.out;
    EXPECT_NE(o.out.find("(16 nodes,"), std::string::npos) << o.out;
    const std::string s = slurp(script);
    for (const char* line : {"#!/bin/bash\n", "#SBATCH --nodes=16\n", "#SBATCH --time=1-12:00:00\n",
                             "#SBATCH --partition=compute\n", "#SBATCH --account=phys7\n",
                             "#SBATCH --signal=TERM@120\n", "#SBATCH --job-name=jamsweep-slurmy\n"})
        EXPECT_NE(s.find(line), std::string::npos) << line << "\n" << s;
    EXPECT_NE(s.find("srun "), std::string::npos) << s;
    EXPECT_NE(s.find("--ntasks=\"$((SLURM_JOB_NUM_NODES + 1))\""), std::string::npos) << s;
    EXPECT_NE(s.find(" run '" + fs::absolute(d / "c.toml").string() + "' --mpi"), std::string::npos)
        << s;
    EXPECT_NE(s.find(jamsweep::test::jamsweepBinary()), std::string::npos) << s;
    EXPECT_EQ(std::system(("bash -n '" + script.string() + "'").c_str()), 0) << s;
}

TEST(SlurmCommand, DefaultsOmitPartitionAndAccount) {
    const fs::path d = freshDir("defaults");
    const auto o =
        runJamsweep("slurm " + (d / "c.toml").string() + " --output " + (d / "job.sh").string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    const std::string s = slurp(d / "job.sh");
    EXPECT_NE(s.find("#SBATCH --nodes=1\n"), std::string::npos) << s;
    EXPECT_NE(s.find("#SBATCH --time=24:00:00\n"), std::string::npos) << s;
    EXPECT_EQ(s.find("--partition"), std::string::npos) << s;
    EXPECT_EQ(s.find("--account"), std::string::npos) << s;
    EXPECT_EQ(s.find("--order"), std::string::npos) << s;
}

TEST(SlurmCommand, PassesTheTaskOrderOnToRun) {
    const fs::path d = freshDir("order");
    auto o = runJamsweep("slurm " + (d / "c.toml").string() + " --order shortest-first");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    const std::string s = slurp(d / "slurmy.sbatch");
    EXPECT_NE(s.find("--mpi --order shortest-first\n"), std::string::npos) << s;
    o = runJamsweep("slurm " + (d / "c.toml").string() + " --order random --output " +
                    (d / "bad.sh").string());
    EXPECT_EQ(o.exit_code, 2) << o.out;
    EXPECT_NE(o.out.find("--order"), std::string::npos) << o.out;
    EXPECT_FALSE(fs::exists(d / "bad.sh"));
}

TEST(SlurmCommand, RefusesABadTimeOrCampaignAndWritesNothing) {
    const fs::path d = freshDir("bad");
    auto o = runJamsweep("slurm " + (d / "c.toml").string() + " --time 90");
    EXPECT_EQ(o.exit_code, 2) << o.out;
    EXPECT_NE(o.out.find("--time"), std::string::npos) << o.out;
    o = runJamsweep("slurm " + (d / "c.toml").string() + " --partition 'a;rm'");
    EXPECT_EQ(o.exit_code, 2) << o.out;
    // Within the 2 minutes the script keeps for checkpointing; an empty name; a directory.
    const std::pair<std::string, std::string> refused[] = {
        {" --time 00:02:00", "--time 00:02:00: within the 2 minutes before the limit"},
        {" --partition ''", "--partition '': not a partition name"},
        {" --account ''", "--account '': not an account name"},
        {" --output " + d.string(), ": a directory; give the script's file name"}};
    for (const auto& [bad, words] : refused)
        EXPECT_TRUE(jamsweep::test::isRefusal(runJamsweep("slurm " + (d / "c.toml").string() + bad),
                                              2, words))
            << bad;
    std::ofstream(d / "broken.toml") << "[campaign]\nname = \"broken\"\n";
    o = runJamsweep("slurm " + (d / "broken.toml").string());
    EXPECT_EQ(o.exit_code, 2) << o.out;
    EXPECT_FALSE(fs::exists(d / "slurmy.sbatch"));
    EXPECT_FALSE(fs::exists(d / "broken.sbatch"));
}

// Several campaign files: one job runs them all (each with its own database, as under `run`),
// named after the first; a bad one among them refuses the lot and writes nothing.
TEST(SlurmCommand, SeveralCampaignsRunInOneJobNamedAfterTheFirst) {
    const fs::path d = freshDir("several");
    std::string other = kCampaign;
    other.replace(other.find("slurmy"), 6, "second");
    std::ofstream(d / "second.toml") << other;
    const auto o =
        runJamsweep("slurm " + (d / "c.toml").string() + " " + (d / "second.toml").string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    const fs::path script = d / "slurmy.sbatch";
    ASSERT_TRUE(fs::exists(script)) << o.out;
    EXPECT_NE(o.out.find("campaigns resume"), std::string::npos) << o.out;
    const std::string s = slurp(script);
    EXPECT_NE(s.find("#SBATCH --job-name=jamsweep-slurmy\n"), std::string::npos) << s;
    EXPECT_NE(s.find("for campaigns slurmy and second."), std::string::npos) << s;
    EXPECT_NE(s.find(" run '" + fs::absolute(d / "c.toml").string() + "' '" +
                     fs::absolute(d / "second.toml").string() + "' --mpi"),
              std::string::npos)
        << s;
    EXPECT_EQ(std::system(("bash -n '" + script.string() + "'").c_str()), 0) << s;
    fs::remove(script);
    // Another text of campaign "slurmy" beside it: they would share a database.
    std::string edited = kCampaign;
    edited.replace(edited.find("nu = [0.62]"), 11, "nu = [0.63]");
    std::ofstream(d / "edited.toml") << edited;
    const auto clash =
        runJamsweep("slurm " + (d / "c.toml").string() + " " + (d / "edited.toml").string());
    EXPECT_EQ(clash.exit_code, 2) << clash.out;
    EXPECT_NE(clash.out.find("two texts of campaign slurmy"), std::string::npos) << clash.out;
    EXPECT_FALSE(fs::exists(script));
    std::ofstream(d / "broken.toml") << "[campaign]\nname = \"broken\"\n";
    const auto bad =
        runJamsweep("slurm " + (d / "c.toml").string() + " " + (d / "broken.toml").string());
    EXPECT_EQ(bad.exit_code, 2) << bad.out;
    EXPECT_FALSE(fs::exists(script));
}

// The log path goes on an #SBATCH line, which sbatch parses by its own rules: '%' is doubled (it
// starts sbatch's file-name patterns), and a directory that line cannot carry is refused before
// anything is written.
TEST(SlurmCommand, TheLogPathSurvivesSbatchsParsingOrIsRefused) {
    const fs::path base = freshDir("paths");
    const fs::path percent = base / "run%1";
    fs::create_directories(percent);
    std::ofstream(percent / "c.toml") << kCampaign;
    auto o = runJamsweep("slurm '" + (percent / "c.toml").string() + "'");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    const std::string s = slurp(percent / "slurmy.sbatch");
    const std::string want =
        "#SBATCH --output=" + fs::absolute(base).string() + "/run%%1/slurmy-slurm-%j.out\n";
    EXPECT_NE(s.find(want), std::string::npos) << s;
    EXPECT_EQ(std::system(("bash -n '" + (percent / "slurmy.sbatch").string() + "'").c_str()), 0);
    for (const char* name : {"with space", "hash#dir", "quote\"dir"}) {
        const fs::path d = base / name;
        fs::create_directories(d);
        std::ofstream(d / "c.toml") << kCampaign;
        o = runJamsweep("slurm '" + (d / "c.toml").string() + "'");
        EXPECT_EQ(o.exit_code, 2) << name << ": " << o.out;
        EXPECT_NE(o.out.find("cannot carry"), std::string::npos) << o.out;
        EXPECT_EQ(o.out.find('\n'), o.out.size() - 1) << "one line: " << o.out;
        EXPECT_FALSE(fs::exists(d / "slurmy.sbatch")) << name;
    }
}

// A script that cannot be written is a storage error in one line, and leaves nothing behind.
TEST(SlurmCommand, AnUnwritableScriptIsAStorageErrorAndLeavesNothing) {
    const fs::path d = freshDir("unwritable");
    const fs::path target = d / "no-such-dir" / "job.sbatch";
    const auto o = runJamsweep("slurm " + (d / "c.toml").string() + " --output " + target.string());
    EXPECT_EQ(o.exit_code, 4) << o.out;
    EXPECT_NE(o.out.find("cannot write the script"), std::string::npos) << o.out;
    EXPECT_EQ(o.out.find('\n'), o.out.size() - 1) << "one line: " << o.out;
    EXPECT_FALSE(fs::exists(d / "no-such-dir"));
    // A file there that slurm did not write is refused and left as it was.
    std::ofstream(d / "job.sbatch") << "old\n";
    const auto foreign = runJamsweep("slurm " + (d / "c.toml").string() + " --output " +
                                     (d / "job.sbatch").string());
    EXPECT_EQ(foreign.exit_code, 2) << foreign.out;
    EXPECT_NE(foreign.out.find("is not a script slurm wrote, or was edited since"),
              std::string::npos)
        << foreign.out;
    EXPECT_EQ(slurp(d / "job.sbatch"), "old\n");
    fs::remove(d / "job.sbatch");
    ASSERT_EQ(runJamsweep("slurm " + (d / "c.toml").string() + " --output " +
                          (d / "job.sbatch").string() + " --time 01:00:00")
                  .exit_code,
              0);
    // One slurm wrote and nobody changed is replaced whole (and no partial file is left).
    const auto ok = runJamsweep("slurm " + (d / "c.toml").string() + " --output " +
                                (d / "job.sbatch").string());
    ASSERT_EQ(ok.exit_code, 0) << ok.out;
    EXPECT_EQ(slurp(d / "job.sbatch").rfind("#!/bin/bash\n", 0), 0u);
    EXPECT_NE(slurp(d / "job.sbatch").find("#SBATCH --time=24:00:00\n"), std::string::npos);
    EXPECT_FALSE(fs::exists(d / "job.sbatch.partial"));
    EXPECT_TRUE((fs::status(d / "job.sbatch").permissions() & fs::perms::owner_exec) !=
                fs::perms::none);
    // A write that fails leaves the script that was there whole: here the partial file's place
    // is taken (a non-empty directory), which is refused and left alone.
    const std::string before = slurp(d / "job.sbatch");
    fs::create_directories(d / "job.sbatch.partial" / "x");
    const auto blocked = runJamsweep("slurm " + (d / "c.toml").string() + " --output " +
                                     (d / "job.sbatch").string());
    EXPECT_EQ(blocked.exit_code, 4) << blocked.out;
    EXPECT_NE(blocked.out.find("in the way"), std::string::npos) << blocked.out;
    EXPECT_EQ(slurp(d / "job.sbatch"), before);
    EXPECT_TRUE(fs::is_directory(d / "job.sbatch.partial" / "x"));
    fs::remove_all(d / "job.sbatch.partial");
    // Edited by hand, as docs/cluster.md invites for srun's --mpi: kept, not overwritten.
    std::string edited = before;
    edited.replace(edited.find("srun "), 5, "srun --mpi=pmix ");
    std::ofstream(d / "job.sbatch") << edited;
    const auto kept = runJamsweep("slurm " + (d / "c.toml").string() + " --output " +
                                  (d / "job.sbatch").string());
    EXPECT_EQ(kept.exit_code, 2) << kept.out;
    EXPECT_EQ(slurp(d / "job.sbatch"), edited);
}

// A partition list, a database given to run (as on a file system without working locks), and
// Slurm's 0 for the partition's own limit.
TEST(SlurmCommand, PassesADatabaseAndTakesPartitionListsAndTheDefaultLimit) {
    const fs::path d = freshDir("db");
    const auto o = runJamsweep("slurm " + (d / "c.toml").string() +
                               " --partition compute,debug --time 00:00:00 --db " +
                               (d / "home" / "c.sqlite").string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    const std::string s = slurp(d / "slurmy.sbatch");
    EXPECT_NE(s.find("#SBATCH --partition=compute,debug\n"), std::string::npos) << s;
    EXPECT_NE(s.find("#SBATCH --time=00:00:00\n"), std::string::npos) << s;
    EXPECT_NE(s.find(" --mpi --db '" + (d / "home" / "c.sqlite").string() + "'"), std::string::npos)
        << s;
    EXPECT_NE(o.out.find(" status " + fs::absolute(d / "c.toml").string() + " --db " +
                         (d / "home" / "c.sqlite").string()),
              std::string::npos)
        << o.out;
    EXPECT_EQ(std::system(("bash -n '" + (d / "slurmy.sbatch").string() + "'").c_str()), 0);
}
