// run, status and query as a user meets them: refusals that write nothing, and query's formats.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "Refusal.hpp"
#include "RunBinary.hpp"
#include "store/ResultStore.hpp"
#include "store/RunFile.hpp"
#include "store/UtcTime.hpp"
#include "sweep/CorrelationRerun.hpp"
#include "sweep/Progress.hpp"
#include "tests/store/StoreTestFiles.hpp"

namespace fs = std::filesystem;

namespace {

using jamsweep::test::isRefusal;
using jamsweep::test::lineCount;
using jamsweep::test::Outcome;

Outcome sh(const std::string& args) {
    return jamsweep::test::runJamsweep(args);
}

fs::path freshDir(const std::string& name) {
    return jamsweep::test::freshDir("cli", name);
}

const char* kSmall = R"toml(
[campaign]
name = "small"
[model]
n = 256
[run]
equilibrate_strain = 0.2
production_strain = 0.6
[grid]
nu = [0.60, 0.64]
gamma = [5e-2, 2e-2]
)toml";

// One small campaign run once and shared by the query tests.
const fs::path& smallCampaign() {
    static const fs::path dir = [] {
        const fs::path d = freshDir("small");
        std::ofstream(d / "small.toml") << kSmall;
        const Outcome o = sh("run " + (d / "small.toml").string() + " --threads 2");
        EXPECT_EQ(o.exit_code, 0) << o.out;
        EXPECT_NE(o.out.find("sweep efficiency"), std::string::npos) << o.out;
        // The CPU time the task threads got: more than nothing, and never more than their busy
        // time (a thread cannot run faster than the wall clock).
        std::smatch m;
        EXPECT_TRUE(std::regex_search(o.out, m, std::regex("CPU share ([0-9.]+) \\(the task")))
            << o.out;
        if (!m.empty()) {
            EXPECT_GT(std::stod(m[1]), 0.0) << o.out;
            EXPECT_LE(std::stod(m[1]), 1.001) << o.out;
        }
        return d;
    }();
    return dir;
}

// status prints the particle-steps left as %.2e; this is that text as a regex (the mantissa's
// point and the exponent's sign literal).
std::string particleStepsPattern(double cost) {
    char printed[32];
    std::snprintf(printed, sizeof printed, "%.2e", cost);
    return std::regex_replace(std::string(printed), std::regex("[.+]"), "\\$&");
}

// SQL: 20 finished copies of task 1 (in no campaign), each its cost in 7200 CPU-s, finished on
// 2026-06-01, so later than tasks dated 2026-01-01 and earlier than any a run records today.
const char* kTwentyNewerCopiesOfTask1 =
    "WITH RECURSIVE k(v) AS (SELECT 1 UNION ALL SELECT v + 1 FROM k WHERE v < 20) "
    "INSERT INTO tasks(key, hash, law, n, eta, dt, skin, equilibrate_strain, production_strain, "
    "nu, gamma, seed, status, attempts, cost, run_file, created_at, finished_at, wall_s, cpu_s) "
    "SELECT t.key || ';copy=' || v, t.hash || v, t.law, t.n, t.eta, t.dt, t.skin, "
    "t.equilibrate_strain, t.production_strain, t.nu, t.gamma, t.seed, 'done', 1, t.cost, "
    "t.run_file, t.created_at, '2026-06-01T00:00:00Z', 1.0, 7200.0 FROM k, tasks t WHERE t.id = 1";

// A one-point-per-rate campaign of 256 particles at nu = 0.62; `run` is extra [run] lines.
std::string writeCampaign(const fs::path& d, const std::string& name, const std::string& gammas,
                          const std::string& run = "") {
    std::ofstream(d / (name + ".toml"))
        << "[campaign]\nname = \"" << name << "\"\n[model]\nn = 256\n[run]\n"
        << "equilibrate_strain = 0.2\nproduction_strain = 0.4\n"
        << run << "[grid]\nnu = [0.62]\ngamma = [" << gammas << "]\n";
    return (d / (name + ".toml")).string();
}

} // namespace

TEST(RunCommand, BadCampaignFilesAreRefusedWithExitCode2AndWriteNothing) {
    const fs::path d = freshDir("bad");
    const std::pair<const char*, const char*> cases[] = {
        {"[campaign]\nname = \"x\"\n[run]\nequilibrate_strain = 1\nproduction_strain = "
         "5\n[grid]\nnu = [0.6]\ngamma = [0]\n",
         "grid.gamma"},
        {"[campaign]\nname = \"x\"\n[run]\nequilibrate_strain = 1\nproduction_strain = 5\nbogus = "
         "1\n[grid]\nnu = [0.6]\ngamma = [1e-2]\n",
         "run.bogus"},
        {"[campaign]\nname = \"x\"\n[run]\nequilibrate_strain = 1\nproduction_strain = "
         "5\n[grid]\nnu = []\ngamma = [1e-2]\n",
         "grid.nu"},
        {"[campaign\nname = \"x\"\n", "syntax"},
        {"[campaign]\nname = \"x\"\n[model]\nlaw = \"hooke\"\n[run]\nequilibrate_strain = "
         "1\nproduction_strain = 5\n[grid]\nnu = [0.6]\ngamma = [1e-2]\n",
         "model.law"},
        // constant pressure: pi <= 0, both axes, pi without the ensemble, an unknown ensemble
        {"[campaign]\nname = \"x\"\n[run]\nensemble = \"constant-pressure\"\nequilibrate_strain "
         "= 1\nproduction_strain = 5\n[grid]\npi = [0]\ngamma = [1e-2]\n",
         "grid.pi[0]: pi must be > 0"},
        {"[campaign]\nname = \"x\"\n[run]\nensemble = \"constant-pressure\"\nequilibrate_strain "
         "= 1\nproduction_strain = 5\n[grid]\nnu = [0.6]\npi = [0.02]\ngamma = [1e-2]\n",
         "grid.pi: give either nu"},
        {"[campaign]\nname = \"x\"\n[run]\nequilibrate_strain = 1\nproduction_strain = "
         "5\n[grid]\npi = [0.02]\ngamma = [1e-2]\n",
         "grid.pi: pi needs"},
        {"[campaign]\nname = \"x\"\n[run]\nensemble = \"isobaric\"\nequilibrate_strain = "
         "1\nproduction_strain = 5\n[grid]\npi = [0.02]\ngamma = [1e-2]\n",
         "run.ensemble: unknown ensemble"},
    };
    for (const auto& [text, key] : cases) {
        std::ofstream(d / "bad.toml") << text;
        EXPECT_TRUE(isRefusal(sh("run " + (d / "bad.toml").string()), 2, key)) << text;
        EXPECT_FALSE(fs::exists(d / "x.sqlite")) << "nothing may be written";
        EXPECT_FALSE(fs::exists(d / "x.runs"));
    }
    const Outcome missing = sh("run " + (d / "nope.toml").string());
    EXPECT_EQ(missing.exit_code, 2) << missing.out;
}

// Without mpirun there is one rank and so no worker; without MPI in the build there is no farm.
// Either way: one line, exit code 2, and no database.
TEST(RunCommand, MpiWithoutWorkersOrWithoutMpiIsRefused) {
    const fs::path d = freshDir("mpi");
    std::ofstream(d / "small.toml") << kSmall;
    const Outcome o = sh("run " + (d / "small.toml").string() + " --mpi");
    EXPECT_EQ(o.exit_code, 2) << o.out;
    if (jamsweep::test::binaryHasMpi()) {
        EXPECT_NE(o.out.find("at least 2 ranks"), std::string::npos) << o.out;
    } else {
        EXPECT_NE(o.out.find("built without MPI"), std::string::npos) << o.out;
        EXPECT_EQ(lineCount(o.out), 1) << o.out;
    }
    EXPECT_FALSE(fs::exists(d / "small.sqlite"));
}

TEST(RunCommand, NumericOptionsOutOfRangeSayWhatTheyWant) {
    // One short line naming the option and the value; CLI11's own check printed the largest
    // double in full (300 digits), and an unsigned seed took -1 as 2^64 - 1.
    const fs::path d = freshDir("numeric");
    std::ofstream(d / "small.toml") << kSmall;
    const std::string file = (d / "small.toml").string();
    const std::pair<std::string, std::string> cases[] = {
        {"run " + file + " --threads 0", "--threads: must be a whole number >= 1, got 0"},
        {"run " + file + " --threads 2.5", "--threads: must be a whole number >= 1, got 2.5"},
        {"run " + file + " --checkpoint-interval -1",
         "--checkpoint-interval: must be a positive number, got -1"},
        {"status " + file + " --threads abc", "--threads: must be a whole number >= 1, got abc"},
        {"slurm " + file + " --nodes 0", "--nodes: must be a whole number >= 1, got 0"},
        {"simulate --nu 0.6 --gamma 0.1 --seed -1", "--seed: must be a whole number >= 1, got -1"},
        {"simulate --nu 0.6 --gamma 0.1 --seed 0", "--seed: must be a whole number >= 1, got 0"},
    };
    for (const auto& [args, message] : cases) {
        const Outcome o = sh(args);
        EXPECT_TRUE(isRefusal(o, 2, message)) << args;
        EXPECT_LT(o.out.size(), 200u) << args << "\n" << o.out;
    }
    EXPECT_FALSE(fs::exists(d / "small.sqlite"));
}

TEST(RunCommand, ANonDatabaseIsRefusedAndLeftAlone) {
    const fs::path d = freshDir("notdb");
    std::ofstream(d / "c.toml") << kSmall;
    std::ofstream(d / "precious.txt") << "my thesis\n";
    const Outcome o =
        sh("run " + (d / "c.toml").string() + " --db " + (d / "precious.txt").string());
    EXPECT_NE(o.exit_code, 0);
    EXPECT_NE(o.out.find("not a jamsweep database"), std::string::npos) << o.out;
    EXPECT_FALSE(fs::exists(d / "precious.txt.lock")) << "nothing may be created beside it";
    EXPECT_FALSE(fs::exists(d / "precious.runs"));
    std::ifstream in(d / "precious.txt");
    std::string content((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(content, "my thesis\n");
}

// A database this user may not write, or in a directory they may not write, is named as such: it
// was "cannot read the database (… attempt to write a readonly database)" from SQLite's probe,
// which cannot make its -shm there. Reading it still works. Root writes anywhere, so as root the
// commands run as nobody, from a copy of the binary that nobody can reach.
TEST(RunCommand, ADatabaseItCannotWriteIsSaidSoNotCalledUnreadable) {
    const bool root = ::geteuid() == 0;
    std::string binary = jamsweep::test::jamsweepBinary();
    if (root) {
        const fs::path bin = freshDir("cannot-write-bin");
        fs::copy_file(binary, bin / "jamsweep");
        for (const fs::path& p : {bin, bin / "jamsweep"})
            fs::permissions(p, fs::perms::owner_all | fs::perms::group_read |
                                   fs::perms::group_exec | fs::perms::others_read |
                                   fs::perms::others_exec);
        binary = "runuser -u nobody -- " + (bin / "jamsweep").string();
        const Outcome probe = jamsweep::test::runCommand(binary + " --version");
        if (probe.exit_code != 0)
            GTEST_SKIP() << "nobody cannot run " << bin / "jamsweep"
                         << " here: " << probe.out;
    }
    const std::string as_user = binary + " ";
    const fs::path d = freshDir("cannot-write");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    std::ofstream(d / "c.toml") << kSmall;
    const fs::perms readable_by_all = fs::perms::owner_read | fs::perms::owner_write |
                                      fs::perms::group_read | fs::perms::others_read;
    for (const fs::path& p : {d / "c.sqlite", d / "c.toml"})
        fs::permissions(p, readable_by_all);
    const std::string before = jamsweep::test::slurp(d / "c.sqlite");
    auto entries = [&d] { return jamsweep::test::directoryNames(d); };
    const auto listed = entries();
    const std::string db = (d / "c.sqlite").string();

    // The directory readable by all, writable by its owner (not by this user, if not root).
    fs::permissions(d, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec);
    if (!root) fs::permissions(d, fs::perms::owner_write, fs::perm_options::remove);
    for (const std::string& args :
         {"resume " + db, "run " + (d / "c.toml").string() + " --db " + db})
        EXPECT_TRUE(isRefusal(jamsweep::test::runCommand(as_user + args), 4,
                              "c.sqlite: cannot write in its directory " + d.string() +
                                  " (Permission denied)"))
            << args;
    const Outcome read = jamsweep::test::runCommand(as_user + "query " + db);
    EXPECT_EQ(read.exit_code, 0) << read.out;
    EXPECT_EQ(entries(), listed) << "nothing created beside it";

    // The directory writable by all, the file by its owner only: refused before it is read (a
    // read would leave a -wal and -shm of this user's beside it).
    fs::permissions(d, fs::perms::all);
    if (!root) fs::permissions(d / "c.sqlite", fs::perms::owner_write, fs::perm_options::remove);
    EXPECT_TRUE(isRefusal(jamsweep::test::runCommand(as_user + "resume " + db), 4,
                          "c.sqlite: cannot write the database (Permission denied)"));
    EXPECT_EQ(entries(), listed) << "nothing created beside it";

    // The file writable by all, but a -shm beside it that is not (another user's reader left it).
    fs::permissions(d / "c.sqlite", fs::perms::all);
    std::ofstream(d / "c.sqlite-shm").flush();
    fs::permissions(d / "c.sqlite-shm", readable_by_all);
    if (!root)
        fs::permissions(d / "c.sqlite-shm", fs::perms::owner_write, fs::perm_options::remove);
    EXPECT_TRUE(isRefusal(jamsweep::test::runCommand(as_user + "resume " + db), 4,
                          "c.sqlite: cannot write " + db + "-shm beside it (Permission denied"));
    fs::remove(d / "c.sqlite-shm");

    fs::permissions(d, fs::perms::owner_all);
    EXPECT_EQ(entries(), listed);
    EXPECT_EQ(jamsweep::test::slurp(d / "c.sqlite"), before);
}

// A log read through a pipe whose reader has gone (`| head`, or a Ctrl-C that ends `| tee` too):
// the run goes on to its end, and the results are in the database (SIGPIPE killed it at the next
// line, leaving its tasks running, before it could checkpoint).
TEST(RunCommand, ARunWhoseLogReaderHasGoneGoesOn) {
    const fs::path d = freshDir("sigpipe");
    std::ofstream(d / "c.toml") << kSmall;
    const Outcome o = jamsweep::test::runCommand(
        "bash -c 'set -o pipefail; " + jamsweep::test::jamsweepBinary() + " run " +
        (d / "c.toml").string() + " --threads 2 2>&1 | head -c 1 > /dev/null; echo " +
        "\"exit ${PIPESTATUS[0]}\"'");
    EXPECT_NE(o.out.find("exit 0"), std::string::npos) << o.out;
    jamsweep::ResultStore store = jamsweep::ResultStore::openForReading(d / "small.sqlite");
    EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM tasks WHERE status = 'done'"), 4);
}

// a.sqlite and a.db would share a.runs, and two campaigns could write one task's run file at once:
// the second database is refused before it is created.
TEST(RunCommand, TwoDatabasesOfOneStemDoNotShareTheirRunFiles) {
    const fs::path d = freshDir("stem");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    fs::copy(smallCampaign() / "small.runs", d / "c.runs", fs::copy_options::recursive);
    fs::remove(d / "c.runs" / ".database"); // as a directory from before the stamps
    std::ofstream(d / "c.toml") << kSmall;
    const Outcome first = sh("resume " + (d / "c.sqlite").string());
    ASSERT_EQ(first.exit_code, 0) << first.out;
    EXPECT_EQ(jamsweep::test::slurp(d / "c.runs" / ".database"),
              fs::weakly_canonical(d / "c.sqlite").string() + "\n");
    const std::string runs_before = jamsweep::test::slurp(d / "c.runs" / ".database");
    const Outcome second = sh("run " + (d / "c.toml").string() + " --db " + (d / "c.db").string());
    EXPECT_EQ(second.exit_code, 4) << second.out;
    EXPECT_EQ(lineCount(second.out), 1) << second.out;
    EXPECT_NE(second.out.find("holds the run files of"), std::string::npos) << second.out;
    EXPECT_FALSE(fs::exists(d / "c.db")) << "nothing may be created";
    EXPECT_FALSE(fs::exists(d / "c.db.lock")) << "nor a lock file beside it";
    EXPECT_EQ(jamsweep::test::slurp(d / "c.runs" / ".database"), runs_before);
    // A rerun for it is refused the same.
    fs::copy_file(d / "c.sqlite", d / "c.db");
    const Outcome rerun = sh("fill-correlations --rerun " + (d / "c.db").string());
    EXPECT_EQ(rerun.exit_code, 4) << rerun.out;
    EXPECT_NE(rerun.out.find("holds the run files of"), std::string::npos) << rerun.out;
    EXPECT_EQ(lineCount(rerun.out), 1) << rerun.out;
    EXPECT_FALSE(fs::exists(d / "c.db.rerun.lock"));
    const Outcome dry = sh("fill-correlations --rerun --dry-run " + (d / "c.db").string());
    EXPECT_EQ(dry.exit_code, 4) << "a dry run says what the run would: " << dry.out;
    // A copy of the database with a copy of its directory is its own.
    fs::copy_file(d / "c.sqlite", d / "e.sqlite");
    fs::copy(d / "c.runs", d / "e.runs", fs::copy_options::recursive);
    const Outcome copy = sh("resume " + (d / "e.sqlite").string());
    EXPECT_EQ(copy.exit_code, 0) << copy.out;
    EXPECT_EQ(jamsweep::test::slurp(d / "e.runs" / ".database"),
              fs::weakly_canonical(d / "e.sqlite").string() + "\n");
}

TEST(RunCommand, AnEditedCampaignDropsThePointsItNoLongerHas) {
    const fs::path d = freshDir("edit");
    std::string text = kSmall;
    std::ofstream(d / "small.toml") << text;
    ASSERT_EQ(sh("run " + (d / "small.toml").string()).exit_code, 0);
    text.replace(text.find("nu = [0.60, 0.64]"), 17, "nu = [0.64]");
    std::ofstream(d / "small.toml") << text;
    const Outcome o = sh("run " + (d / "small.toml").string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_NE(o.out.find("2 tasks of an earlier version"), std::string::npos) << o.out;
    const Outcome q = sh("query " + (d / "small.sqlite").string() +
                         " --format csv --sql \"SELECT count(*) AS n FROM results\"");
    EXPECT_EQ(q.out, "n\n2\n");
    const Outcome all = sh("query " + (d / "small.sqlite").string() +
                           " --format csv --sql \"SELECT count(*) AS n FROM task_results\"");
    EXPECT_EQ(all.out, "n\n4\n") << "the dropped points' results are kept";
}

TEST(QueryCommand, CsvHasTheResultsColumnsAndFullPrecision) {
    const fs::path db = smallCampaign() / "small.sqlite";
    const Outcome o = sh("query " + db.string() + " --format csv");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_EQ(lineCount(o.out), 5) << o.out; // header and four tasks
    EXPECT_EQ(
        o.out.rfind("campaign,law,n,eta,dt,nu,gamma,seed,sigma,sigma_err,pi,pi_err,temperature,"
                    "temperature_err,coordination,coordination_err,strain",
                    0),
        0u)
        << o.out;
    EXPECT_NE(o.out.find("0.050000000000000003"), std::string::npos) << "dt with 17 digits";
}

TEST(QueryCommand, FiltersAndJson) {
    const fs::path db = smallCampaign() / "small.sqlite";
    const Outcome o = sh("query " + db.string() + " --format json --nu-min 0.62 --gamma-max 0.03");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_EQ(o.out.front(), '[');
    EXPECT_NE(o.out.find("\"nu\": 0.64000000000000001"), std::string::npos) << o.out;
    EXPECT_EQ(o.out.find("\"nu\": 0.59999999999999998"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("\"gamma\": 0.02"), std::string::npos) << o.out;
    EXPECT_EQ(o.out.find("\"gamma\": 0.050000000000000003"), std::string::npos) << o.out;
    const Outcome none = sh("query " + db.string() + " --format json --law hertz");
    EXPECT_EQ(none.out, "[]\n");
}

// A database whose header reads but whose results table is damaged fails when a command reaches
// that page: one line that names the file (commands read several) and says it is damaged, before
// any output, and the file is left as it was.
TEST(QueryCommand, ADatabaseDamagedPastItsHeaderIsNamed) {
    const fs::path d = freshDir("damaged");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    std::int64_t page = 0, size = 0;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForReading(d / "c.sqlite");
        page = store.database().queryInt(
            "SELECT rootpage FROM sqlite_master WHERE name = 'task_results'");
        size = store.database().queryInt("PRAGMA page_size");
    }
    ASSERT_GT(page, 1);
    {
        std::fstream f(d / "c.sqlite", std::ios::in | std::ios::out | std::ios::binary);
        f.seekp((page - 1) * size);
        const std::string junk(static_cast<std::size_t>(size), '\xA5');
        f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
    }
    const std::string before = jamsweep::test::slurp(d / "c.sqlite");
    for (const char* command : {"query", "fit"}) {
        EXPECT_TRUE(isRefusal(sh(std::string(command) + " " + (d / "c.sqlite").string()), 4,
                              "c.sqlite: the database is damaged"))
            << command;
    }
    EXPECT_EQ(jamsweep::test::slurp(d / "c.sqlite"), before);
}

TEST(QueryCommand, SqlIsReadOnlyAndLeavesTheDatabaseUnchanged) {
    const fs::path db = smallCampaign() / "small.sqlite";
    const auto before = fs::last_write_time(db);
    const Outcome sel =
        sh("query " + db.string() + " --format csv --sql \"SELECT count(*) AS n FROM results\"");
    EXPECT_EQ(sel.out, "n\n4\n");
    const Outcome del = sh("query " + db.string() + " --sql \"DELETE FROM task_results\"");
    EXPECT_EQ(del.exit_code, 2) << del.out;
    EXPECT_EQ(lineCount(del.out), 1) << del.out;
    EXPECT_NE(del.out.find("not a read-only statement"), std::string::npos) << del.out;
    // VACUUM INTO writes another file, which SQLite would create before query_only stops it.
    const fs::path copy = db.parent_path() / "vacuumed.sqlite";
    const Outcome vacuum =
        sh("query " + db.string() + " --sql \"VACUUM INTO '" + copy.string() + "'\"");
    EXPECT_EQ(vacuum.exit_code, 2) << vacuum.out;
    EXPECT_FALSE(fs::exists(copy));
    EXPECT_EQ(
        sh("query " + db.string() + " --format csv --sql \"SELECT count(*) AS n FROM results\"")
            .out,
        "n\n4\n");
    EXPECT_EQ(fs::last_write_time(db), before);
    // A blob as SQLite's literal (its NUL kept), and two columns of one name as two JSON keys.
    EXPECT_EQ(sh("query " + db.string() + " --format csv --sql \"SELECT X'00FF' AS b\"").out,
              "b\nX'00FF'\n");
    EXPECT_EQ(sh("query " + db.string() + " --format json --sql \"SELECT 1 AS a, 2 AS a\"").out,
              "[\n{\"a\": 1, \"a_2\": 2}\n]\n");
    // SQL that does not prepare is bad input (exit 2), in SQLite's words.
    EXPECT_TRUE(isRefusal(sh("query " + db.string() + " --sql \"SELEC 1\""), 2,
                          "sql: near \"SELEC\": syntax error"));
    EXPECT_NE(sh("query " + db.string() + " --sql \"SELECT nosuch FROM results\"")
                  .out.find("sql: no such column: nosuch"),
              std::string::npos);
    for (const char* bad : {"\"\"", "\"SELECT 1; SELECT 2\""}) {
        const Outcome o = sh("query " + db.string() + " --sql " + bad);
        EXPECT_EQ(o.exit_code, 2) << bad << ": " << o.out;
        EXPECT_EQ(lineCount(o.out), 1) << o.out;
    }
    EXPECT_EQ(
        sh("query " + db.string() + " --format json --sql \"SELECT 9223372036854775807 AS big\"")
            .out,
        "[\n{\"big\": 9223372036854775807}\n]\n");
}

TEST(QueryCommand, BoundsPrintedToSixDigitsSelectTheirGridValue) {
    // 10^-1.25 stored in full, asked for as the 6 digits fit and status print it, 0.0562341:
    // below the value, so the upper bound needs the tolerance (the lower one would not).
    const fs::path d = freshDir("bounds");
    std::string text = kSmall;
    text.replace(text.find("gamma = [5e-2, 2e-2]"), 20, "gamma = [5.6234132519034908e-2]");
    std::ofstream(d / "small.toml") << text;
    ASSERT_EQ(sh("run " + (d / "small.toml").string() + " --threads 2").exit_code, 0);
    const Outcome o = sh("query " + (d / "small.sqlite").string() +
                         " --format csv --gamma-min 0.0562341 --gamma-max 0.0562341 --nu-min "
                         "0.64 --nu-max 0.64");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_EQ(lineCount(o.out), 2) << o.out; // the header and the one task at nu 0.64
    EXPECT_NE(o.out.find(",0.0562341325"), std::string::npos) << o.out;
}

TEST(QueryCommand, ConflictingOrUnknownSelectionsAreRefused) {
    const fs::path dir = smallCampaign();
    const std::string db = (dir / "small.sqlite").string();
    const std::pair<std::string, std::string> cases[] = {
        {"query " + db + " --db " + db, "not both"},
        {"query " + db + " --campaign nosuch", "no campaign nosuch in " + db + " (it holds small)"},
        {"query " + db + " --law hooke", "unknown contact law 'hooke'"},
        {"query " + db + " --law linear --sql \"SELECT 1\"", "--law into it"},
        {"query " + (dir / "small.toml").string() + " --db " + db + " --campaign other",
         "other is not the campaign of"},
        {"query " + (dir / "small.toml").string() + " --db " + db + " --sql \"SELECT 1\"",
         "replaces the campaign selection"},
        {"query " + db + " --gamma-min 0", "gamma-min: must be a positive number, got 0"},
        {"query " + db + " --nu-max -0.5", "nu-max: must be a positive number, got -0.5"},
        {"query " + db + " --nu-min 2", "nu-min: must be a volume fraction in (0, 1], got 2"},
        {"query " + db + " --nu-min 0.65 --nu-max 0.64",
         "nu-min 0.65 is above nu-max 0.64: the range is empty"},
        {"query " + db + " --gamma-min 0.1 --gamma-max 0.01",
         "gamma-min 0.1 is above gamma-max 0.01: the range is empty"},
    };
    for (const auto& [args, word] : cases)
        EXPECT_TRUE(isRefusal(sh(args), 2, word)) << args;
    // A campaign file with --db: that campaign's rows of that database, not every campaign's.
    const fs::path shared = freshDir("shared-query") / "shared.sqlite";
    fs::copy_file(dir / "small.sqlite", shared);
    std::string other = kSmall;
    other.replace(other.find("name = \"small\""), 14, "name = \"other\"");
    other.replace(other.find("nu = [0.60, 0.64]"), 17, "nu = [0.62]");
    std::ofstream(shared.parent_path() / "other.toml") << other;
    ASSERT_EQ(sh("run " + (shared.parent_path() / "other.toml").string() + " --db " +
                 shared.string() + " --threads 2")
                  .exit_code,
              0);
    const Outcome all = sh("query " + shared.string() + " --format csv");
    EXPECT_EQ(lineCount(all.out), 7) << all.out; // header, small's 4 and other's 2
    const Outcome one = sh("query " + (shared.parent_path() / "other.toml").string() + " --db " +
                           shared.string() + " --format csv");
    ASSERT_EQ(one.exit_code, 0) << one.out;
    EXPECT_EQ(lineCount(one.out), 3) << one.out;
    EXPECT_EQ(one.out.find("\nsmall,"), std::string::npos) << one.out;
}

// Several databases are one table, in one order; a task in a database and in its copy (a
// snapshot beside the working one) is one row, the fuller of the two; a missing one is an error
// before any row.
TEST(QueryCommand, SeveralDatabasesAreOneTable) {
    const fs::path dir = smallCampaign();
    const fs::path d = freshDir("several-query");
    fs::copy_file(dir / "small.sqlite", d / "copy.sqlite");
    std::string other = kSmall;
    other.replace(other.find("name = \"small\""), 14, "name = \"other\"");
    other.replace(other.find("nu = [0.60, 0.64]"), 17, "nu = [0.62]");
    std::ofstream(d / "other.toml") << other;
    ASSERT_EQ(sh("run " + (d / "other.toml").string() + " --threads 2").exit_code, 0);
    const std::string small = (dir / "small.sqlite").string(), copy = (d / "copy.sqlite").string(),
                      other_db = (d / "other.sqlite").string();
    // The copy lags: a snapshot taken before fill-correlations filled its correlations. Given
    // first, its rows still give way to the fuller ones.
    {
        jamsweep::sql::Database lagging(d / "copy.sqlite",
                                        jamsweep::sql::Database::Mode::ReadWrite);
        lagging.exec("UPDATE task_results SET sigma_pi_corr = NULL");
        ASSERT_EQ(lagging.changes(), 4);
    }
    const Outcome all = sh("query " + copy + " " + small + " " + other_db + " --format csv");
    ASSERT_EQ(all.exit_code, 0) << all.out;
    EXPECT_EQ(lineCount(all.out), 7) << all.out; // header, small's 4 once, other's 2
    // Ordered by campaign, then nu and Gamma: other's rows first although its database is last.
    EXPECT_EQ(all.out.find("\nother,"), all.out.find('\n')) << all.out;
    EXPECT_LT(all.out.rfind("\nother,"), all.out.find("\nsmall,")) << all.out;
    const std::size_t g2 = all.out.find(",0.59999999999999998,0.02,"),
                      g5 = all.out.find(",0.59999999999999998,0.050000000000000003,");
    ASSERT_NE(g2, std::string::npos) << all.out;
    EXPECT_LT(g2, g5) << all.out;
    // The same rows as each database alone, header once.
    EXPECT_EQ(all.out,
              sh("query " + other_db + " --format csv").out +
                  sh("query " + small + " --format csv")
                      .out.substr(sh("query " + small + " --format csv").out.find('\n') + 1));
    const Outcome filtered =
        sh("query " + small + " " + other_db + " --format csv --nu-min 0.61 --nu-max 0.63");
    EXPECT_EQ(lineCount(filtered.out), 3) << filtered.out;
    EXPECT_NE(sh("query " + small + " " + other_db + " --campaign small --format csv")
                  .out.find("\nsmall,"),
              std::string::npos);
    const std::pair<std::string, std::string> refused[] = {
        {"query " + small + " " + other_db + " --campaign nosuch",
         "no campaign nosuch in the 2 databases (they hold small, other)"},
        {"query " + small + " " + other_db + " --sql \"SELECT 1\"",
         "sql: a statement reads one database; give one, not 2"},
        {"query " + (d / "other.toml").string() + " " + small + " --db " + other_db,
         "db: with --db give one campaign file"},
    };
    for (const auto& [args, word] : refused)
        EXPECT_TRUE(isRefusal(sh(args), 2, word)) << args;
    const Outcome missing = sh("query " + small + " " + (d / "nosuch.sqlite").string());
    EXPECT_EQ(missing.exit_code, 4) << missing.out;
    EXPECT_EQ(lineCount(missing.out), 1) << missing.out;
    EXPECT_NE(missing.out.find("nosuch.sqlite: no such database"), std::string::npos);
}

TEST(StatusCommand, CountsByStatus) {
    const Outcome o = sh("status " + (smallCampaign() / "small.toml").string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_NE(o.out.find("small"), std::string::npos);
    EXPECT_NE(o.out.find("       0        0        4        0"), std::string::npos) << o.out;
}

// A rerun of fill-correlations --rerun that waits in its <run file>.rerun is listed, with its task,
// and said to be running while the database's rerun lock is held.
TEST(StatusCommand, ACampaignFileNotRunOrEditedSaysWhatRunWouldDo) {
    // Status counts the stored tasks; a file never run, or edited since, would otherwise go
    // unseen (exit 4 "no such database", or 0 pending for an edited grid).
    const fs::path d = freshDir("status-file");
    const fs::path file = d / "small.toml";
    std::ofstream(file) << kSmall;
    const Outcome fresh = sh("status " + file.string());
    EXPECT_EQ(fresh.exit_code, 0) << fresh.out;
    EXPECT_NE(fresh.out.find("not run yet"), std::string::npos) << fresh.out;
    EXPECT_NE(fresh.out.find(": 4 tasks, "), std::string::npos) << fresh.out;
    EXPECT_FALSE(fs::exists(d / "small.sqlite")) << "status must not create the database";
    ASSERT_EQ(sh("run " + file.string() + " --threads 2").exit_code, 0);
    const Outcome same = sh("status " + file.string());
    EXPECT_EQ(same.exit_code, 0) << same.out;
    EXPECT_EQ(same.out.find("differs"), std::string::npos) << same.out;
    std::string text = kSmall;
    text.replace(text.find("nu = [0.60, 0.64]"), 17, "nu = [0.64, 0.66, 0.68]");
    std::ofstream(file) << text;
    const Outcome edited = sh("status " + file.string());
    EXPECT_EQ(edited.exit_code, 0) << edited.out;
    EXPECT_NE(edited.out.find("       0        0        4        0"), std::string::npos)
        << edited.out;
    EXPECT_NE(edited.out.find("differs from the text campaign small was run with: `jamsweep run` "
                              "adds 4 tasks"),
              std::string::npos)
        << edited.out;
    EXPECT_NE(edited.out.find("drops 2 from the campaign"), std::string::npos) << edited.out;
    // Another campaign's file against this database: not in it yet.
    std::string other = kSmall;
    other.replace(other.find("name = \"small\""), 14, "name = \"other\"");
    std::ofstream(d / "other.toml") << other;
    const Outcome absent =
        sh("status " + (d / "other.toml").string() + " --db " + (d / "small.sqlite").string());
    EXPECT_NE(absent.out.find("campaign other is not in"), std::string::npos) << absent.out;
    EXPECT_NE(absent.out.find("--db " + (d / "small.sqlite").string() + "` adds it"),
              std::string::npos)
        << absent.out;
    // Its tasks at nu 0.64 are small's, done: run only links them. Edited to add nu 0.60 as
    // well, which small has done too, the tasks it adds cost nothing.
    other.replace(other.find("nu = [0.60, 0.64]"), 17, "nu = [0.64]");
    std::ofstream(d / "other.toml") << other;
    ASSERT_EQ(sh("run " + (d / "other.toml").string() + " --db " + (d / "small.sqlite").string())
                  .exit_code,
              0);
    other.replace(other.find("nu = [0.64]"), 11, "nu = [0.60, 0.64]");
    std::ofstream(d / "other.toml") << other;
    const Outcome linked =
        sh("status " + (d / "other.toml").string() + " --db " + (d / "small.sqlite").string());
    const std::string linked_note =
        "adds 2 tasks (0 particle-steps, not counted above; 2 of them "
        "done already in the database, which the run only links: "
        "another campaign's, or dropped by an earlier edit) and drops 0";
    EXPECT_NE(linked.out.find(linked_note), std::string::npos) << linked.out;
    // Tasks an earlier edit dropped are in no campaign, and done: the same (it said "under
    // another campaign" of a database with one campaign).
    const std::string alone_db = (d / "alone.sqlite").string();
    ASSERT_EQ(sh("run " + (d / "other.toml").string() + " --db " + alone_db).exit_code, 0);
    other.replace(other.find("nu = [0.60, 0.64]"), 17, "nu = [0.64]");
    std::ofstream(d / "other.toml") << other;
    ASSERT_EQ(sh("run " + (d / "other.toml").string() + " --db " + alone_db).exit_code, 0);
    other.replace(other.find("nu = [0.64]"), 11, "nu = [0.60, 0.64]");
    std::ofstream(d / "other.toml") << other;
    const Outcome dropped = sh("status " + (d / "other.toml").string() + " --db " + alone_db);
    EXPECT_NE(dropped.out.find(linked_note), std::string::npos) << dropped.out;
    // A campaign file never run into a --db that does not exist: the run it suggests names it.
    const Outcome elsewhere =
        sh("status " + (d / "other.toml").string() + " --db " + (d / "new.sqlite").string());
    EXPECT_EQ(elsewhere.exit_code, 0) << elsewhere.out;
    EXPECT_NE(elsewhere.out.find("--db " + (d / "new.sqlite").string() + "` starts it"),
              std::string::npos)
        << elsewhere.out;
    // --db beside another database named directly is refused, not dropped nor read as a second
    // database (--db is the campaign files'); the same database both ways is read once.
    const std::string small_db = (d / "small.sqlite").string();
    for (const char* command : {"status ", "resume "})
        EXPECT_TRUE(isRefusal(
            sh(std::string(command) + small_db + " --db " + (d / "typo.sqlite").string()), 2,
            "db: give the database as the target or with --db, not both (" + small_db + " and " +
                (d / "typo.sqlite").string()))
            << command;
    const Outcome both_ways = sh("status " + small_db + " --db " + small_db);
    EXPECT_EQ(both_ways.exit_code, 0) << both_ways.out;
    EXPECT_FALSE(fs::exists(d / "new.sqlite"));
    EXPECT_FALSE(fs::exists(d / "typo.sqlite"));
}

TEST(StatusCommand, ListsTheRerunsThatWaitInTheirSideFiles) {
    const fs::path d = freshDir("status-rerun");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    const std::string db = (d / "c.sqlite").string();
    const Outcome none = sh("status " + db);
    ASSERT_EQ(none.exit_code, 0) << none.out;
    EXPECT_EQ(none.out.find(" of fill-correlations --rerun"), std::string::npos) << none.out;
    std::string run_file;
    {
        jamsweep::ResultStore ro = jamsweep::ResultStore::openForReading(d / "c.sqlite");
        auto st = ro.database().prepare(
            "SELECT run_file FROM tasks WHERE nu = 0.64 AND gamma = 0.02 AND seed = 1");
        ASSERT_TRUE(st.step());
        run_file = st.getText(0);
    }
    fs::create_directories(d / "c.runs");
    std::ofstream(d / "c.runs" / (run_file + ".rerun")) << "checkpoint";
    std::ofstream(d / "c.runs" / "0123456789abcdef.h5.rerun") << "stray";
    const Outcome stopped = sh("status " + db);
    ASSERT_EQ(stopped.exit_code, 0) << stopped.out;
    EXPECT_NE(stopped.out.find(db + ": 2 reruns of fill-correlations --rerun stopped (the same "
                                    "command continues them), their checkpoints in"),
              std::string::npos)
        << stopped.out;
    EXPECT_NE(stopped.out.find("\n  linear nu=0.64 Gamma=0.02 seed=1\n"), std::string::npos)
        << stopped.out;
    EXPECT_NE(stopped.out.find("  0123456789abcdef.h5 (no task of this database)"),
              std::string::npos)
        << stopped.out;
    {
        auto lock = jamsweep::rerunLock(d / "c.sqlite");
        const Outcome running = sh("status " + db);
        EXPECT_NE(running.out.find("2 reruns of fill-correlations --rerun running now"),
                  std::string::npos)
            << running.out;
    }
    // A side file with a checkpoint a quarter of the way says how far the rerun is (its step
    // against the task's cost / N); one of another task, or unreadable, says nothing.
    double cost = 0;
    std::int64_t n = 0;
    {
        jamsweep::ResultStore ro = jamsweep::ResultStore::openForReading(d / "c.sqlite");
        auto st = ro.database().prepare("SELECT cost, n FROM tasks WHERE run_file = ?");
        st.bind(1, run_file);
        ASSERT_TRUE(st.step());
        cost = st.getDouble(0), n = st.getInt(1);
    }
    jamsweep::RunFileContents c =
        jamsweep::RunFile::read(smallCampaign() / "small.runs" / run_file);
    ASSERT_TRUE(c.checkpoint.has_value());
    const double steps = cost / static_cast<double>(n);
    c.checkpoint->step = static_cast<std::uint64_t>(steps) / 4;
    jamsweep::RunFile::write(d / "c.runs" / (run_file + ".rerun"), c.parameters, c.series,
                             &*c.checkpoint);
    const Outcome progress = sh("status " + db);
    char line[160];
    std::snprintf(line, sizeof line,
                  "\n  linear nu=0.64 Gamma=0.02 seed=1, checkpoint at step %.3g of %.3g (25%%)\n",
                  static_cast<double>(c.checkpoint->step), steps);
    EXPECT_NE(progress.out.find(line), std::string::npos) << line << progress.out;
}

// Several databases: a row per campaign, a total row, the particle-steps left (the cost of the
// unfinished tasks, N strain / (Gamma dt) each), and a database named twice is counted once.
// A failed task the next run retries (attempts below the file's max_attempts, 3 by default) is
// work left; one that has used its attempts is not.
TEST(StatusCommand, FailedTasksThatWillBeRetriedCountAsLeft) {
    const fs::path d = freshDir("status-retry");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    double retried = 0;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        store.database().exec(
            "UPDATE tasks SET status = 'failed', attempts = 1, error = 'x' WHERE id = 1;"
            "UPDATE tasks SET status = 'failed', attempts = 3, error = 'y' WHERE id = 2;");
        auto st = store.database().prepare("SELECT cost FROM tasks WHERE id = 1");
        ASSERT_TRUE(st.step());
        retried = st.getDouble(0);
    }
    const std::string expected_left = particleStepsPattern(retried);
    const Outcome o = sh("status " + (d / "c.sqlite").string() + " --threads 1");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_TRUE(std::regex_search(
        o.out, std::regex("small +0 +0 +2 +2 +" + expected_left + " +[0-9][^ ]*\n")))
        << o.out;
    EXPECT_NE(o.out.find("and of the 1 failed ones the next run retries"), std::string::npos)
        << o.out;
}

// The ETA runs the particle-steps left at the particle-steps per CPU-second of the 20 most
// recently finished tasks of the law (older, slower ones left out); without CPU times (tasks
// from before schema 5) at the wall-time rate of the law's finished tasks, marked with *.
TEST(StatusCommand, TheEtaIsAtTheCpuTimeRateOfTheLatestTasksOfTheLaw) {
    const fs::path d = freshDir("status-rate");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    const std::string db = (d / "c.sqlite").string();
    double left = 0;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        jamsweep::sql::Database& sq = store.database();
        ASSERT_EQ(sq.queryInt("SELECT count(*) FROM tasks WHERE status = 'done' AND cpu_s > 0"), 4)
            << "a run records each task's CPU time";
        auto st = sq.prepare("SELECT cost FROM tasks WHERE id = 1");
        ASSERT_TRUE(st.step());
        left = st.getDouble(0);
        // Three old tasks at a rate 1e4 times slower, then 20 new ones (in no campaign) that
        // run `left` particle-steps in 7200 CPU-s each: the ETA of task 1 is 2 hours on 1 core.
        sq.exec(std::string("UPDATE tasks SET status = 'pending' WHERE id = 1;"
                            "UPDATE tasks SET cpu_s = cost * 1e4, finished_at = "
                            "'2026-01-01T00:00:00Z' WHERE id > 1;") +
                kTwentyNewerCopiesOfTask1);
    }
    const std::string left_re = particleStepsPattern(left);
    const Outcome o = sh("status " + db + " --threads 1");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_TRUE(std::regex_search(o.out, std::regex("small +1 +0 +3 +0 +" + left_re + " +2h00m\n")))
        << o.out;
    // None of them finished while a process of this machine ran the database (its one process,
    // the run that made it, started after them): the rate is from any machine, and says so.
    char rate[96];
    std::snprintf(rate, sizeof rate,
                  "linear %.3g (20 tasks, on any machine: 0 ran whole on this one)", left / 7200.0);
    EXPECT_NE(o.out.find(rate), std::string::npos) << o.out;
    EXPECT_EQ(o.out.find("wall-time rate"), std::string::npos) << o.out;
    // One task runs on one core, however many there are.
    EXPECT_TRUE(std::regex_search(sh("status " + db + " --threads 2").out,
                                  std::regex(left_re + " +2h00m\n")));

    // Two copies run whole, twice as fast, under a process of this machine (the one the run
    // recorded: the tests run where they ran it) that was killed at 12:00, one of them finishing
    // a minute after its last heartbeat. Not this machine's: a third, faster still, finished 10
    // minutes after it; a fourth under a process of another machine; a fifth that finished under
    // this machine's process but was continued from a checkpoint (its CPU time, carried over,
    // exceeds its last segment), and a sixth the same over a minute. Two are enough: the ETA of
    // task 1 is now 1 hour.
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        jamsweep::sql::Database& sq = store.database();
        sq.exec("INSERT INTO processes(host, pid, code_version, threads, command, started_at, "
                "last_seen_at, machine) SELECT 'h', 1, 'v', 1, 'run', '2026-07-01T00:00:00Z', "
                "'2026-07-01T12:00:00Z', machine FROM processes WHERE machine IS NOT NULL LIMIT 1;"
                "INSERT INTO processes(host, pid, code_version, threads, command, started_at, "
                "last_seen_at, ended_at, machine) VALUES ('h', 2, 'v', 1, 'run', "
                "'2026-08-01T00:00:00Z', '2026-08-02T00:00:00Z', '2026-08-02T00:00:00Z', "
                "'Other CPU, 64 CPUs');"
                "UPDATE tasks SET started_at = '2026-07-01T10:00:00Z', finished_at = "
                "'2026-07-01T11:00:00Z', cpu_s = 3600 WHERE key LIKE '%;copy=1';"
                "UPDATE tasks SET started_at = '2026-07-01T11:01:00Z', finished_at = "
                "'2026-07-01T12:01:00Z', cpu_s = 3600 WHERE key LIKE '%;copy=2';"
                "UPDATE tasks SET started_at = '2026-07-01T12:09:00Z', finished_at = "
                "'2026-07-01T12:10:00Z', cpu_s = 1 WHERE key LIKE '%;copy=3';"
                "UPDATE tasks SET started_at = '2026-08-01T11:59:00Z', finished_at = "
                "'2026-08-01T12:00:00Z', cpu_s = 1 WHERE key LIKE '%;copy=4';"
                "UPDATE tasks SET started_at = '2026-07-01T11:30:00Z', finished_at = "
                "'2026-07-01T11:40:00Z', cpu_s = 1200 WHERE key LIKE '%;copy=5';"
                // Continued too, a short last segment: 100 CPU-s in 60 s (a 60 s slack took it).
                "UPDATE tasks SET started_at = '2026-07-01T11:49:00Z', finished_at = "
                "'2026-07-01T11:50:00Z', cpu_s = 100 WHERE key LIKE '%;copy=8';");
        ASSERT_EQ(sq.queryInt("SELECT count(*) FROM processes WHERE pid = 1"), 1);
    }
    const Outcome here = sh("status " + db + " --threads 1");
    ASSERT_EQ(here.exit_code, 0) << here.out;
    EXPECT_TRUE(
        std::regex_search(here.out, std::regex("small +1 +0 +3 +0 +" + left_re + " +1h00m\n")))
        << here.out;
    std::snprintf(rate, sizeof rate, "linear %.3g (2 tasks on it)", left / 3600.0);
    EXPECT_NE(here.out.find(rate), std::string::npos) << here.out;
    EXPECT_NE(here.out.find("on this machine ("), std::string::npos) << here.out;

    // A process of another machine running the database now (its heartbeat a minute old): the
    // ETA is at that machine's rate, from the two tasks it ran whole (4 times as fast again).
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        const std::string beat = jamsweep::utcNow();
        store.database().exec(
            "INSERT INTO processes(host, pid, code_version, threads, command, started_at, "
            "last_seen_at, machine) VALUES ('login', 3, 'v', 1, 'run', '2026-09-01T00:00:00Z', '" +
            beat +
            "', 'Fast CPU, 8 CPUs');"
            "UPDATE tasks SET started_at = '2026-09-01T01:00:00Z', finished_at = "
            "'2026-09-01T01:15:00Z', cpu_s = 900 WHERE key LIKE '%;copy=6' OR key LIKE "
            "'%;copy=7';");
    }
    const Outcome now = sh("status " + db + " --threads 1");
    ASSERT_EQ(now.exit_code, 0) << now.out;
    EXPECT_TRUE(
        std::regex_search(now.out, std::regex("small +1 +0 +3 +0 +" + left_re + " +15m00s\n")))
        << now.out;
    EXPECT_NE(now.out.find("on the machine running them now (Fast CPU, 8 CPUs)"), std::string::npos)
        << now.out;

    // No CPU times: the wall-time rate of the campaign's three finished tasks, marked.
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        store.database().exec("UPDATE tasks SET cpu_s = NULL; UPDATE tasks SET wall_s = "
                              "cost * 3600 / " +
                              std::to_string(left) + " WHERE id IN (2, 3, 4)");
    }
    const Outcome w = sh("status " + db + " --threads 1");
    ASSERT_EQ(w.exit_code, 0) << w.out;
    EXPECT_TRUE(std::regex_search(w.out, std::regex(left_re + " +1h00m\\*\n"))) << w.out;
    EXPECT_NE(w.out.find("no finished task has a CPU time yet"), std::string::npos) << w.out;
    EXPECT_NE(w.out.find("* at the wall-time rate of the finished tasks of the law"),
              std::string::npos)
        << w.out;
}

// A task runs on one core: the ETA is no shorter than the largest task left on its own, also in
// the total of several campaigns (which share the cores). Without --threads the cores are those
// of the process running the campaigns now.
TEST(StatusCommand, NoTaskSpreadsOverTwoCoresAndTheCoresAreThoseOfTheRunningProcess) {
    const fs::path d = freshDir("status-cores");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "a.sqlite");
    double cost1 = 0, sum = 0, largest = 0;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "a.sqlite");
        jamsweep::sql::Database& sq = store.database();
        sq.exec(std::string("UPDATE tasks SET status = 'pending';") + kTwentyNewerCopiesOfTask1);
        auto st = sq.prepare("SELECT id, cost FROM tasks WHERE status = 'pending'");
        while (st.step()) {
            if (st.getInt(0) == 1) cost1 = st.getDouble(1);
            sum += st.getDouble(1), largest = std::max(largest, st.getDouble(1));
        }
    }
    ASSERT_GT(cost1, 0);
    ASSERT_LT(sum / 8, largest) << "the four tasks' costs differ (two shear rates)";
    fs::copy_file(d / "a.sqlite", d / "b.sqlite");
    // The rate: task 1's cost in 7200 CPU-s.
    const auto hours = [&](double cost) { return jamsweep::formatDuration(cost / cost1 * 7200); };
    const std::string a = (d / "a.sqlite").string(), b = (d / "b.sqlite").string();
    const std::string left = particleStepsPattern(sum), both = particleStepsPattern(2 * sum);
    const auto row = [](const std::string& name, const std::string& left, const std::string& eta) {
        return std::regex(name + " +[48] +0 +0 +0 +" + left + " +" + eta + "\n");
    };
    const Outcome one = sh("status " + a + " --threads 1");
    EXPECT_TRUE(std::regex_search(one.out, row("small", left, hours(sum)))) << one.out;
    const Outcome two = sh("status " + a + " --threads 2");
    EXPECT_TRUE(std::regex_search(two.out, row("small", left, hours(std::max(sum / 2, largest)))))
        << two.out;
    EXPECT_NE(two.out.find("on 2 cores (--threads), one task a core"), std::string::npos)
        << two.out;
    // Eight cores: the largest task alone, in each row and in the total of both (not their sum).
    const Outcome eight = sh("status " + a + " " + b + " --threads 8");
    EXPECT_TRUE(std::regex_search(eight.out, row("small", left, hours(largest)))) << eight.out;
    EXPECT_TRUE(std::regex_search(eight.out, row("total", both, hours(largest)))) << eight.out;
    // Two cores for both: their work shares the cores.
    const Outcome shared = sh("status " + a + " " + b + " --threads 2");
    EXPECT_TRUE(std::regex_search(shared.out, row("total", both, hours(sum)))) << shared.out;

    // A process running them now with --threads 3 (its heartbeat a minute old): 3 cores.
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "a.sqlite");
        store.database().exec(
            "INSERT INTO processes(host, pid, code_version, threads, command, started_at, "
            "last_seen_at, machine) VALUES ('h', 3, 'v', 3, 'run', '2026-09-01T00:00:00Z', '" +
            jamsweep::utcNow() + "', 'Fast CPU, 8 CPUs')");
    }
    const Outcome three = sh("status " + a);
    EXPECT_TRUE(std::regex_search(three.out, row("small", left, hours(std::max(sum / 3, largest)))))
        << three.out;
    EXPECT_NE(three.out.find("on 3 cores (the threads of the processes running them)"),
              std::string::npos)
        << three.out;
    // The same process in b too (one process runs both databases: counted once), and another
    // running b with 2 threads: 5 cores.
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "b.sqlite");
        const std::string beat = jamsweep::utcNow();
        store.database().exec(
            "INSERT INTO processes(host, pid, code_version, threads, command, started_at, "
            "last_seen_at, machine) VALUES ('h', 3, 'v', 3, 'run', '2026-09-01T00:00:00Z', '" +
            beat + "', 'Fast CPU, 8 CPUs'), ('h', 4, 'v', 2, 'run', '2026-09-01T00:00:00Z', '" +
            beat + "', 'Fast CPU, 8 CPUs')");
    }
    const Outcome five = sh("status " + a + " " + b);
    EXPECT_NE(five.out.find("on 5 cores (the threads of the processes running them)"),
              std::string::npos)
        << five.out;
    EXPECT_TRUE(
        std::regex_search(five.out, row("total", both, hours(std::max(2 * sum / 5, largest)))))
        << five.out;
}

TEST(StatusCommand, SeveralDatabasesGetATotalRowAndTheParticleStepsLeft) {
    const fs::path d = freshDir("status-many");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "a.sqlite");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "b.sqlite");
    double left = 0;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "b.sqlite");
        store.database().exec("UPDATE tasks SET status = 'pending' WHERE gamma < 0.03");
        auto st = store.database().prepare(
            "SELECT n, equilibrate_strain + production_strain, gamma, dt FROM tasks "
            "WHERE status = 'pending'");
        int pending = 0;
        while (st.step()) {
            left += st.getDouble(0) * st.getDouble(1) / (st.getDouble(2) * st.getDouble(3));
            ++pending;
        }
        ASSERT_EQ(pending, 2);
        // The run that made it recorded its process; here it is given known times, and a second
        // process that was killed (no end, its last heartbeat at 03:00) is added.
        ASSERT_EQ(store.database().queryInt(
                      "SELECT count(*) FROM processes WHERE outcome = 'finished' AND command LIKE "
                      "'jamsweep run %small.toml --threads 2' AND threads = 2"),
                  1);
        // ... with the machine it ran on (schema 4): the processor and the CPUs it could use.
        ASSERT_EQ(store.database().queryInt(
                      "SELECT count(*) FROM processes WHERE machine LIKE '%, _% CPU%'"),
                  1);
        store.database().exec(
            "UPDATE processes SET started_at = '2026-12-14T01:30:00Z', last_seen_at = "
            "'2026-12-14T02:00:00Z', ended_at = '2026-12-14T02:00:00Z';"
            "INSERT INTO processes(host, pid, code_version, threads, command, started_at, "
            "last_seen_at) VALUES ('elsewhere', 1, 'v', 1, 'run', '2026-12-14T02:30:00Z', "
            "'2026-12-14T03:00:00Z')");
    }
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "a.sqlite");
        store.database().exec("UPDATE processes SET started_at = '2026-12-14T01:00:00Z', "
                              "last_seen_at = '2026-12-14T02:00:00Z', ended_at = "
                              "'2026-12-14T02:00:00Z'");
    }
    const std::string expected_left = particleStepsPattern(left);
    const std::string a = (d / "a.sqlite").string(), b = (d / "b.sqlite").string();
    const Outcome o = sh("status " + a + " " + b + " " + a + " --threads 1");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    const std::regex row_a("small +0 +0 +4 +0 +0 +-\n");
    const std::regex row_b("small +2 +0 +2 +0 +" + expected_left + " +\\S+\n");
    const std::regex total("total +2 +0 +6 +0 +" + expected_left + " +\\S+\n");
    EXPECT_TRUE(std::regex_search(o.out, row_a)) << o.out;
    EXPECT_TRUE(std::regex_search(o.out, row_b)) << o.out;
    EXPECT_TRUE(std::regex_search(o.out, total)) << o.out;
    // Wall time: a 01:00-02:00; b 01:30-02:00 and 02:30-03:00; together 01:00-02:00, 02:30-03:00.
    EXPECT_TRUE(std::regex_search(
        o.out, std::regex("a\\.sqlite: 1 process \\(0 killed, 0 open[^\n]*, "
                          "2026-12-14T01:00:00Z to 2026-12-14T02:00:00Z, wall time 1h00m\n")))
        << o.out;
    EXPECT_TRUE(std::regex_search(
        o.out, std::regex("a\\.sqlite: [^\n]* on [^ ]+ \\([^\n]*, [0-9]+ CPUs?\\), 2026-12-14")))
        << o.out;
    EXPECT_TRUE(std::regex_search(
        o.out, std::regex("b\\.sqlite: 2 processes \\(0 killed, 1 open[^\n]*elsewhere, "
                          "2026-12-14T01:30:00Z to 2026-12-14T03:00:00Z, wall time 1h00m\n")))
        << o.out;
    EXPECT_NE(o.out.find("all: wall time 1h30m (the processes recorded in 2 of the 2 databases"),
              std::string::npos)
        << o.out;
    // header, two rows, total, the legend, a line per database, the union
    EXPECT_EQ(lineCount(o.out), 8) << o.out;
    // One database: no total row. --db is the database of the campaign file given, not another
    // one besides the file's own.
    EXPECT_EQ(sh("status " + a).out.find("total"), std::string::npos);
    const Outcome with_db =
        sh("status " + (smallCampaign() / "small.toml").string() + " --db " + b);
    ASSERT_EQ(with_db.exit_code, 0) << with_db.out;
    EXPECT_EQ(with_db.out.find("total"), std::string::npos) << with_db.out;
    EXPECT_TRUE(std::regex_search(with_db.out, row_b)) << with_db.out;
    EXPECT_EQ(lineCount(with_db.out), 4) << with_db.out; // header, the row, the legend, processes
    // A missing one among them is refused before anything is printed (a storage error, exit code
    // 4, as for every command that reads a database).
    const Outcome bad = sh("status " + a + " " + (d / "missing.sqlite").string());
    EXPECT_EQ(bad.exit_code, 4) << bad.out;
    EXPECT_EQ(lineCount(bad.out), 1) << bad.out;
    EXPECT_NE(bad.out.find("missing.sqlite"), std::string::npos) << bad.out;
    // Finished tasks but no process recorded (run by a build before schema 3 kept them, or
    // copied in): said so, not "no process has run it".
    std::filesystem::copy_file(d / "a.sqlite", d / "c.sqlite");
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        store.database().exec("DELETE FROM processes");
    }
    const Outcome unrecorded = sh("status " + (d / "c.sqlite").string());
    ASSERT_EQ(unrecorded.exit_code, 0) << unrecorded.out;
    EXPECT_NE(unrecorded.out.find("c.sqlite: no process recorded (its 4 finished tasks ran before "
                                  "it recorded processes, or came from another database)"),
              std::string::npos)
        << unrecorded.out;
}

// A resumed task continues from its checkpoint, so the work left is its cost less what the
// checkpoint holds; a run file of another task, or none, leaves the cost whole.
TEST(StatusCommand, TheWorkLeftIsLessWhatTheCheckpointsOfUnfinishedTasksHold) {
    const fs::path d = freshDir("status-checkpointed");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    fs::copy(smallCampaign() / "small.runs", d / "c.runs", fs::copy_options::recursive);
    double cost1 = 0, cost2 = 0;
    std::int64_t n = 0;
    std::string file1, file2;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        jamsweep::sql::Database& sq = store.database();
        sq.exec("UPDATE tasks SET status = 'pending' WHERE id IN (1, 2)");
        auto st = sq.prepare("SELECT cost, n, run_file FROM tasks WHERE id IN (1, 2) ORDER BY id");
        ASSERT_TRUE(st.step());
        cost1 = st.getDouble(0), n = st.getInt(1), file1 = st.getText(2);
        ASSERT_TRUE(st.step());
        cost2 = st.getDouble(0), file2 = st.getText(2);
    }
    // Task 1's checkpoint a quarter of the way; task 2's file replaced by task 1's (foreign).
    jamsweep::RunFileContents one = jamsweep::RunFile::read(d / "c.runs" / file1);
    ASSERT_TRUE(one.checkpoint.has_value());
    const std::uint64_t step = static_cast<std::uint64_t>(cost1 / static_cast<double>(n)) / 4;
    one.checkpoint->step = step;
    jamsweep::RunFile::write(d / "c.runs" / file1, one.parameters, one.series, &*one.checkpoint);
    fs::copy_file(d / "c.runs" / file1, d / "c.runs" / file2, fs::copy_options::overwrite_existing);
    const double left = cost1 - static_cast<double>(n) * static_cast<double>(step) + cost2;
    const Outcome o = sh("status " + (d / "c.sqlite").string() + " --threads 1");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_TRUE(std::regex_search(
        o.out, std::regex("small +2 +0 +2 +0 +" + particleStepsPattern(left) + " ")))
        << o.out;
    EXPECT_NE(o.out.find("less what the checkpoints of 1 of them hold"), std::string::npos)
        << o.out;
    // Without the run files, both count whole.
    fs::remove_all(d / "c.runs");
    const Outcome whole = sh("status " + (d / "c.sqlite").string() + " --threads 1");
    EXPECT_TRUE(std::regex_search(
        whole.out, std::regex("small +2 +0 +2 +0 +" + particleStepsPattern(cost1 + cost2) + " ")))
        << whole.out;
    EXPECT_NE(whole.out.find("counted whole (none has a checkpoint)"), std::string::npos)
        << whole.out;
}

// A database recorded without the Sigma-Pi correlation gets it back from the run files, bit for
// bit what the runs recorded (and their friction errors with it); a missing file, a file that
// does not hold the recorded result (a partial run's), or one whose samples do not reproduce the
// run leaves the result as it was; a running campaign's database is refused; with nothing to
// fill, the file is not touched.
TEST(FillCorrelationsCommand, RecomputesTheCorrelationFromTheRunFilesBitForBit) {
    const fs::path d = freshDir("fill");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    fs::copy(smallCampaign() / "small.runs", d / "c.runs", fs::copy_options::recursive);
    struct Kept {
        double rho, friction_err;
        std::string file;
    };
    std::vector<Kept> kept;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        auto st = store.database().prepare(
            "SELECT r.sigma_pi_corr, r.friction_err, t.run_file FROM task_results r JOIN tasks t "
            "ON t.id = r.task_id ORDER BY t.id");
        while (st.step()) {
            EXPECT_FALSE(st.isNull(0)) << "the runs recorded their correlation";
            kept.push_back({st.getDouble(0), st.getDouble(1), st.getText(2)});
        }
        store.database().exec(
            "UPDATE task_results SET sigma_pi_corr = NULL, friction_err = 0.5 * friction_err");
    }
    ASSERT_EQ(kept.size(), 4u);
    // task 2: no run file; task 3: one production sample of Sigma altered; task 4: its file's
    // checkpoint as if mid-run
    fs::remove(d / "c.runs" / kept[1].file);
    jamsweep::RunFileContents three = jamsweep::RunFile::read(d / "c.runs" / kept[2].file);
    three.series.values[jamsweep::kSigma].back() *= 1.0 + 1e-12;
    jamsweep::RunFile::write(d / "c.runs" / kept[2].file, three.parameters, three.series,
                             &*three.checkpoint);
    jamsweep::RunFileContents four = jamsweep::RunFile::read(d / "c.runs" / kept[3].file);
    four.checkpoint->step /= 2;
    jamsweep::RunFile::write(d / "c.runs" / kept[3].file, four.parameters, four.series,
                             &*four.checkpoint);
    {
        // A campaign running on it: refused, nothing changed.
        auto lock = jamsweep::ResultStore::lockForWriting(d / "c.sqlite");
        const Outcome busy = sh("fill-correlations " + (d / "c.sqlite").string());
        EXPECT_NE(busy.exit_code, 0) << busy.out;
        EXPECT_EQ(lineCount(busy.out), 1) << busy.out;
    }
    const Outcome o = sh("fill-correlations " + (d / "c.sqlite").string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_NE(o.out.find("1 of 4 results without a Sigma-Pi correlation filled from their run "
                         "files (1 without a run file, 0 unusable, 1 not holding the recorded "
                         "result, 1 whose samples did not reproduce the run, 0 with too few "
                         "blocks for one)\n"),
              std::string::npos)
        << o.out;
    {
        jamsweep::ResultStore ro = jamsweep::ResultStore::openForReading(d / "c.sqlite");
        auto st = ro.database().prepare(
            "SELECT r.sigma_pi_corr, r.friction_err FROM task_results r ORDER BY r.task_id");
        for (std::size_t k = 0; k < kept.size(); ++k) {
            ASSERT_TRUE(st.step());
            if (k > 0) {
                EXPECT_TRUE(st.isNull(0)) << "task " << k + 1;
                EXPECT_EQ(st.getDouble(1), 0.5 * kept[k].friction_err) << "untouched";
            } else {
                EXPECT_EQ(st.getDouble(0), kept[k].rho);
                EXPECT_EQ(st.getDouble(1), kept[k].friction_err);
            }
        }
    }
    // Bad input: a file that does not exist, and an empty one; neither is created nor changed.
    const Outcome missing = sh("fill-correlations " + (d / "none.sqlite").string());
    EXPECT_EQ(missing.exit_code, 4) << missing.out;
    EXPECT_NE(missing.out.find("none.sqlite: no such database"), std::string::npos) << missing.out;
    EXPECT_FALSE(fs::exists(d / "none.sqlite"));
    const Outcome directory = sh("query " + d.string());
    EXPECT_EQ(directory.exit_code, 4) << directory.out;
    EXPECT_NE(directory.out.find(": a directory, not a database"), std::string::npos)
        << directory.out;
    std::ofstream(d / "empty.sqlite").close();
    const Outcome empty = sh("fill-correlations " + (d / "empty.sqlite").string());
    EXPECT_EQ(empty.exit_code, 4) << empty.out;
    EXPECT_EQ(fs::file_size(d / "empty.sqlite"), 0u) << empty.out;
    EXPECT_FALSE(fs::exists(d / "empty.sqlite.lock"));
    // Again: only the three it could not fill are left, nothing more is filled, and the file is
    // not written.
    fs::remove(d / "c.sqlite-wal"), fs::remove(d / "c.sqlite-shm");
    const std::string before = jamsweep::test::slurp(d / "c.sqlite");
    const Outcome again = sh("fill-correlations " + (d / "c.sqlite").string());
    EXPECT_NE(again.out.find("0 of 3 results"), std::string::npos) << again.out;
    EXPECT_EQ(jamsweep::test::slurp(d / "c.sqlite"), before);
}

// A run file whose means are the recorded ones but whose error is not (another build's error rule,
// which would pick another blocking level for the correlation too) is not taken.
TEST(FillCorrelationsCommand, AFileWhoseErrorDiffersFromTheRecordedOneIsNotTaken) {
    const fs::path d = freshDir("fill-error");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    fs::copy(smallCampaign() / "small.runs", d / "c.runs", fs::copy_options::recursive);
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        store.database().exec("UPDATE task_results SET sigma_pi_corr = NULL;"
                              "UPDATE task_results SET pi_err = pi_err * (1 + 1e-12) "
                              "WHERE task_id = 1");
    }
    const Outcome o = sh("fill-correlations " + (d / "c.sqlite").string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_NE(o.out.find("3 of 4 results without a Sigma-Pi correlation filled from their run "
                         "files (0 without a run file, 0 unusable, 1 not holding the recorded "
                         "result,"),
              std::string::npos)
        << o.out;
}

// The run files of another machine are gone: --rerun runs the tasks again to write them (without
// the lock: a campaign may be running on the database), and the fill takes the correlation only
// from a rerun that reproduced the recorded result bit for bit, so it is the run's own.
TEST(FillCorrelationsCommand, RerunWritesTheGoneRunFilesAgainAndFillsOnlyWhatItReproduces) {
    const fs::path d = freshDir("fill-rerun");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    const std::string db = (d / "c.sqlite").string();
    std::vector<std::pair<double, double>> kept; // rho, friction_err
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "c.sqlite");
        auto st = store.database().prepare(
            "SELECT sigma_pi_corr, friction_err FROM task_results ORDER BY task_id");
        while (st.step())
            kept.emplace_back(st.getDouble(0), st.getDouble(1));
        // Task 2's recorded Sigma as another build might have left it: no rerun reproduces it.
        store.database().exec(
            "UPDATE task_results SET sigma_pi_corr = NULL, friction_err = 0.5 * friction_err;"
            "UPDATE task_results SET sigma = sigma * (1 + 1e-12) WHERE task_id = 2");
    }
    ASSERT_EQ(kept.size(), 4u);
    auto runFiles = [&] {
        std::error_code ec;
        int n = 0;
        for (const auto& e : fs::directory_iterator(d / "c.runs", ec))
            n += e.path().extension() == ".h5";
        return n;
    };
    auto nullCount = [&] {
        jamsweep::ResultStore ro = jamsweep::ResultStore::openForReading(d / "c.sqlite");
        auto st =
            ro.database().prepare("SELECT count(*) FROM task_results WHERE sigma_pi_corr IS NULL");
        EXPECT_TRUE(st.step());
        return st.getInt(0);
    };
    // Bad input: the rerun options without --rerun.
    for (const char* option : {"--gamma-min 0.01", "--checkpoint-interval 30", "--dry-run"}) {
        const Outcome bad = sh("fill-correlations " + db + " " + option);
        EXPECT_EQ(bad.exit_code, 2) << option << ": " << bad.out;
        EXPECT_EQ(lineCount(bad.out), 1) << bad.out;
    }
    // A dry run lists the four (no run file at all) and runs and writes nothing; --gamma-min above
    // 0.02 leaves the two at 0.05.
    const std::string before = jamsweep::test::slurp(d / "c.sqlite");
    const Outcome dry = sh("fill-correlations --rerun --dry-run " + db);
    ASSERT_EQ(dry.exit_code, 0) << dry.out;
    EXPECT_NE(dry.out.find("4 results without a Sigma-Pi correlation have no run file holding "
                           "them; would rerun 4"),
              std::string::npos)
        << dry.out;
    const Outcome fast = sh("fill-correlations --rerun --dry-run --gamma-min 0.03 " + db);
    EXPECT_NE(fast.out.find("would rerun 2 ("), std::string::npos) << fast.out;
    EXPECT_NE(fast.out.find("particle-steps, Gamma >= 0.03), cheapest first"), std::string::npos)
        << fast.out;
    // The ranges: nu 0.64 at Gamma 0.02 is the one task in both.
    const Outcome one =
        sh("fill-correlations --rerun --dry-run --gamma-max 0.03 --nu-min 0.62 " + db);
    EXPECT_NE(one.out.find("would rerun 1 ("), std::string::npos) << one.out;
    EXPECT_NE(one.out.find("Gamma <= 0.03, nu >= 0.62), cheapest first"), std::string::npos)
        << one.out;
    EXPECT_NE(one.out.find("  linear nu=0.64 Gamma=0.02 seed=1 ("), std::string::npos) << one.out;
    const Outcome band = sh("fill-correlations --rerun --dry-run --nu-min 0.6 --nu-max 0.6 " + db);
    EXPECT_NE(band.out.find("would rerun 2 ("), std::string::npos) << band.out;
    EXPECT_NE(band.out.find("nu in [0.6, 0.6])"), std::string::npos) << band.out;
    // An empty range, or a range without --rerun: one line, exit 2, nothing written.
    for (const char* option :
         {"--rerun --nu-min 0.65 --nu-max 0.6", "--rerun --gamma-min 0.05 --gamma-max 0.02",
          "--nu-min 0.6", "--gamma-max 0.03", "--rerun --nu-max nan", "--rerun --nu-min 0",
          "--rerun --gamma-max -1", "--rerun --nu-max 64"}) {
        const Outcome empty = sh("fill-correlations " + db + " " + option);
        EXPECT_EQ(empty.exit_code, 2) << option << ": " << empty.out;
        EXPECT_EQ(lineCount(empty.out), 1) << empty.out;
    }
    EXPECT_NE(sh("fill-correlations " + db + " --rerun --gamma-max -1")
                  .out.find("gamma_max -1: must be a positive number"),
              std::string::npos);
    EXPECT_NE(sh("fill-correlations " + db + " --rerun --nu-max 64")
                  .out.find("nu_max 64: must be a volume fraction in (0, 1]"),
              std::string::npos);
    const Outcome empty = sh("fill-correlations --rerun --nu-min 0.65 --nu-max 0.6 " + db);
    EXPECT_NE(empty.out.find("nu_min 0.65 is above nu_max 0.6: the range is empty"),
              std::string::npos)
        << empty.out;
    EXPECT_FALSE(fs::exists(d / "c.runs"));
    EXPECT_EQ(jamsweep::test::slurp(d / "c.sqlite"), before);
    {
        // Another rerun of the same database: refused before anything runs.
        auto other = jamsweep::rerunLock(d / "c.sqlite");
        const Outcome twice = sh("fill-correlations --rerun " + db);
        EXPECT_EQ(twice.exit_code, 4) << twice.out;
        EXPECT_EQ(lineCount(twice.out), 1) << twice.out;
        EXPECT_FALSE(fs::exists(d / "c.runs"));
    }
    {
        // A campaign running on it: the reruns run, the three that reproduce the result are put
        // in place and the other is dropped, the fill is refused (exit 4, saying how to finish),
        // and the database is unchanged.
        auto lock = jamsweep::ResultStore::lockForWriting(d / "c.sqlite");
        const Outcome busy = sh("fill-correlations --rerun --threads 2 " + db);
        EXPECT_EQ(busy.exit_code, 4) << busy.out;
        std::ptrdiff_t same = 0, differs = 0;
        const std::regex outcome("rerun linear [^:]*: ([A-Za-z ]*[A-Za-z])");
        for (std::sregex_iterator it(busy.out.begin(), busy.out.end(), outcome), end; it != end;
             ++it)
            (((*it)[1] == "reproduced the recorded result") ? same : differs) += 1;
        EXPECT_EQ(same, 3) << busy.out;
        EXPECT_EQ(differs, 1) << busy.out;
        EXPECT_NE(busy.out.find("DID NOT reproduce the recorded result"), std::string::npos);
        EXPECT_NE(busy.out.find("fill them in with `jamsweep fill-correlations`"),
                  std::string::npos)
            << busy.out;
        EXPECT_EQ(runFiles(), 3);
        for (const auto& e : fs::directory_iterator(d / "c.runs"))
            if (e.path().filename() != ".database") { // the directory's claim
                EXPECT_EQ(e.path().extension(), ".h5") << "no side file left: " << e.path();
            }
        EXPECT_EQ(nullCount(), 4);
    }
    // Free again: the plain fill takes the three reproduced ones, bit for bit what the runs
    // recorded, with their friction errors; task 2's new file does not hold its recorded result.
    const Outcome o = sh("fill-correlations " + db);
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_NE(o.out.find("3 of 4 results without a Sigma-Pi correlation filled from their run "
                         "files (1 without a run file, 0 unusable, 0 not holding the recorded "
                         "result, 0 whose samples did not reproduce the run, 0 with too few "
                         "blocks for one)"),
              std::string::npos)
        << o.out;
    jamsweep::ResultStore ro = jamsweep::ResultStore::openForReading(d / "c.sqlite");
    auto st = ro.database().prepare(
        "SELECT sigma_pi_corr, friction_err FROM task_results ORDER BY task_id");
    for (std::size_t k = 0; k < kept.size(); ++k) {
        ASSERT_TRUE(st.step());
        if (k == 1) {
            EXPECT_TRUE(st.isNull(0));
            EXPECT_EQ(st.getDouble(1), 0.5 * kept[k].second) << "untouched";
        } else {
            EXPECT_EQ(st.getDouble(0), kept[k].first) << "task " << k + 1;
            EXPECT_EQ(st.getDouble(1), kept[k].second) << "task " << k + 1;
        }
    }
    // Nothing left to rerun but task 2, which differs again.
    const Outcome again = sh("fill-correlations --rerun " + db);
    ASSERT_EQ(again.exit_code, 0) << again.out;
    EXPECT_NE(again.out.find("1 results without a Sigma-Pi correlation have no run file holding "
                             "them; rerunning 1"),
              std::string::npos)
        << again.out;
    EXPECT_NE(again.out.find("DID NOT reproduce"), std::string::npos) << again.out;
}

// Two databases' reruns share one pool of workers, cheapest first over both, and the budget is
// over both: a database with one rerun does not leave the other workers idle.
TEST(FillCorrelationsCommand, RerunsOfSeveralDatabasesShareOnePoolAndOneBudget) {
    const fs::path d = freshDir("fill-pool");
    std::vector<double> costs;
    for (const char* name : {"c.sqlite", "e.sqlite"}) {
        fs::copy_file(smallCampaign() / "small.sqlite", d / name);
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / name);
        store.database().exec("UPDATE task_results SET sigma_pi_corr = NULL");
        auto st = store.database().prepare("SELECT cost FROM tasks ORDER BY cost");
        costs.clear();
        while (st.step())
            costs.push_back(st.getDouble(0));
    }
    ASSERT_EQ(costs.size(), 4u);
    ASSERT_LT(costs[1], costs[2]) << "two cheap tasks (Gamma 0.05) and two dear ones";
    const std::string both = (d / "c.sqlite").string() + " " + (d / "e.sqlite").string();
    // Three cheap ones fit: both of c's and one of e's (per database, each would get two).
    char budget[64];
    std::snprintf(budget, sizeof budget, "%.17g", 3.0 * costs[1] * (1 + 1e-9));
    const Outcome dry = sh("fill-correlations --rerun --dry-run --max-particle-steps " +
                           std::string(budget) + " " + both);
    ASSERT_EQ(dry.exit_code, 0) << dry.out;
    EXPECT_NE(dry.out.find("c.sqlite: 4 results without a Sigma-Pi correlation have no run file "
                           "holding them; would rerun 2 ("),
              std::string::npos)
        << dry.out;
    EXPECT_NE(dry.out.find("e.sqlite: 4 results without a Sigma-Pi correlation have no run file "
                           "holding them; would rerun 1 ("),
              std::string::npos)
        << dry.out;
    EXPECT_NE(dry.out.find("in all: 3 reruns ("), std::string::npos) << dry.out;
    // The real thing, on two workers: each rerun says whose it is, all reproduce, both are filled.
    const Outcome run = sh("fill-correlations --rerun --threads 2 --max-particle-steps " +
                           std::string(budget) + " " + both);
    ASSERT_EQ(run.exit_code, 0) << run.out;
    std::ptrdiff_t in_c = 0, in_e = 0;
    const std::regex line(
        "rerun linear [^\\[]*\\[([ce])\\.sqlite\\]: reproduced the recorded result");
    for (std::sregex_iterator it(run.out.begin(), run.out.end(), line), end; it != end; ++it)
        ((*it)[1] == "c" ? in_c : in_e) += 1;
    EXPECT_EQ(in_c, 2) << run.out;
    EXPECT_EQ(in_e, 1) << run.out;
    EXPECT_NE(run.out.find("c.sqlite: 2 of 4 results without a Sigma-Pi correlation filled"),
              std::string::npos)
        << run.out;
    EXPECT_NE(run.out.find("e.sqlite: 1 of 4 results without a Sigma-Pi correlation filled"),
              std::string::npos)
        << run.out;
}

// The use it is for: a database recorded before schema 6, with its run files. Made here from the
// small campaign's by taking the column out again (as a schema-5 file has none); the fill gives
// back every run's own value, and migrates the file to 6.
TEST(FillCorrelationsCommand, FillsASchema5DatabaseAndMigratesIt) {
    const fs::path d = freshDir("fill-v5");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "c.sqlite");
    fs::copy(smallCampaign() / "small.runs", d / "c.runs", fs::copy_options::recursive);
    std::vector<double> rho;
    {
        jamsweep::sql::Database db(d / "c.sqlite", jamsweep::sql::Database::Mode::ReadWriteCreate);
        auto st = db.prepare("SELECT sigma_pi_corr FROM task_results ORDER BY task_id");
        while (st.step())
            rho.push_back(st.getDouble(0));
        auto view = db.prepare("SELECT sql FROM sqlite_master WHERE name = 'results'");
        ASSERT_TRUE(view.step());
        const std::string v6 = view.getText(0);
        const std::string v5 = std::regex_replace(v6, std::regex(",\\s*r\\.sigma_pi_corr"), "");
        ASSERT_NE(v5, v6);
        db.exec("DROP VIEW results; ALTER TABLE task_results DROP COLUMN sigma_pi_corr; " + v5 +
                "; UPDATE meta SET value = '5' WHERE key = 'schema_version'; PRAGMA user_version "
                "= 5;");
    }
    ASSERT_EQ(rho.size(), 4u);
    const Outcome o = sh("fill-correlations " + (d / "c.sqlite").string());
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_NE(o.out.find("4 of 4 results"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("migrated from schema 5 to 6"), std::string::npos) << o.out;
    jamsweep::ResultStore ro = jamsweep::ResultStore::openForReading(d / "c.sqlite");
    EXPECT_EQ(ro.schemaVersion(), 6);
    std::vector<double> back;
    auto by_id = ro.database().prepare("SELECT sigma_pi_corr FROM task_results ORDER BY task_id");
    while (by_id.step())
        back.push_back(by_id.getDouble(0));
    EXPECT_EQ(back, rho) << "bit for bit each run's own";
}

// The CPU-time rate pools the databases given: the 20 latest finished tasks of the law in any of
// them, so a campaign whose own finished tasks are old and slow gets the newer rate another
// database measured. The total row is the sum of the rows: marked * when an open row's ETA is at
// the wall-time rate, and "?" when an open row has no rate at all.
TEST(StatusCommand, TheRateIsPooledOverTheDatabasesAndTheTotalCarriesTheMarks) {
    const fs::path d = freshDir("status-pooled");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "a.sqlite");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "b.sqlite");
    const std::string a = (d / "a.sqlite").string(), b = (d / "b.sqlite").string();
    double left = 0;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "b.sqlite");
        jamsweep::sql::Database& sq = store.database();
        auto st = sq.prepare("SELECT cost FROM tasks WHERE id = 1");
        ASSERT_TRUE(st.step());
        left = st.getDouble(0);
        // b: task 1 pending, the other three finished long ago at a rate 1e4 times slower.
        sq.exec("UPDATE tasks SET status = 'pending' WHERE id = 1;"
                "UPDATE tasks SET cpu_s = cost * 1e4, finished_at = '2026-01-01T00:00:00Z' "
                "WHERE id > 1");
    }
    {
        // a: its four finished tasks as old and slow, and 20 newer ones (in no campaign) that ran
        // `left` particle-steps in 7200 CPU-s each.
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "a.sqlite");
        store.database().exec(std::string("UPDATE tasks SET cpu_s = cost * 1e4, finished_at = "
                                          "'2026-01-01T00:00:00Z';") +
                              kTwentyNewerCopiesOfTask1);
    }
    const std::string left_re = particleStepsPattern(left);
    const Outcome o = sh("status " + a + " " + b + " --threads 1");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_TRUE(std::regex_search(o.out, std::regex("small +1 +0 +3 +0 +" + left_re + " +2h00m\n")))
        << o.out;
    EXPECT_TRUE(std::regex_search(o.out, std::regex("total +1 +0 +7 +0 +" + left_re + " +2h00m\n")))
        << o.out;
    char rate[32];
    std::snprintf(rate, sizeof rate, "linear %.3g (20 tasks, ", left / 7200.0);
    EXPECT_NE(o.out.find(rate), std::string::npos) << o.out;
    // b alone has only its own slow tasks: 1e4 times longer.
    EXPECT_EQ(sh("status " + b + " --threads 1").out.find("2h00m"), std::string::npos);

    // b's campaign as Hertz, whose finished tasks have a wall time but no CPU time: its row and
    // the total at the wall-time rate, marked.
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "b.sqlite");
        store.database().exec("UPDATE tasks SET law = 'hertz', cpu_s = NULL; UPDATE tasks SET "
                              "wall_s = cost * 3600 / " +
                              std::to_string(left) + " WHERE id > 1");
    }
    const Outcome w = sh("status " + a + " " + b + " --threads 1");
    ASSERT_EQ(w.exit_code, 0) << w.out;
    EXPECT_TRUE(
        std::regex_search(w.out, std::regex("small +1 +0 +3 +0 +" + left_re + " +1h00m\\*\n")))
        << w.out;
    EXPECT_TRUE(
        std::regex_search(w.out, std::regex("total +1 +0 +7 +0 +" + left_re + " +1h00m\\*\n")))
        << w.out;
    EXPECT_NE(w.out.find("* at the wall-time rate"), std::string::npos) << w.out;

    // Nor a wall time: no rate for Hertz, so neither that row nor the total has an ETA.
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(d / "b.sqlite");
        store.database().exec("UPDATE tasks SET wall_s = NULL");
    }
    const Outcome q = sh("status " + a + " " + b + " --threads 1");
    ASSERT_EQ(q.exit_code, 0) << q.out;
    EXPECT_TRUE(std::regex_search(q.out, std::regex("small +1 +0 +3 +0 +" + left_re + " +\\?\n")))
        << q.out;
    EXPECT_TRUE(std::regex_search(q.out, std::regex("total +1 +0 +7 +0 +" + left_re + " +\\?\n")))
        << q.out;
}

// A constant-pressure campaign in the same database as a constant-volume one: query shows both,
// with the measured nu and its error for the constant-pressure tasks, and status counts both.
TEST(QueryCommand, ConstantPressureResultsSitNextToConstantVolumeOnes) {
    const fs::path d = freshDir("mixed");
    fs::copy_file(smallCampaign() / "small.sqlite", d / "mixed.sqlite");
    std::ofstream(d / "cp.toml") << R"toml(
[campaign]
name = "cp"
[model]
n = 256
[run]
ensemble = "constant-pressure"
equilibrate_strain = 0.5
production_strain = 0.6
[grid]
pi = [0.02]
gamma = [5e-2]
)toml";
    const std::string db = (d / "mixed.sqlite").string();
    const Outcome run = sh("run " + (d / "cp.toml").string() + " --db " + db);
    ASSERT_EQ(run.exit_code, 0) << run.out;
    const Outcome o = sh("query " + db +
                         " --format csv --sql \"SELECT campaign, ensemble, nu, nu_err, pi_target "
                         "FROM results ORDER BY campaign, nu\"");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    EXPECT_EQ(lineCount(o.out), 6)
        << o.out; // header, one constant-pressure and four constant-volume
    EXPECT_NE(o.out.find("cp,constant-pressure,0.6"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("small,constant-volume,0.59999999999999998,,\n"), std::string::npos)
        << o.out;
    const Outcome table = sh("query " + db);
    ASSERT_EQ(table.exit_code, 0) << table.out;
    EXPECT_NE(table.out.find("constant-pressure"), std::string::npos) << table.out;
    const Outcome status = sh("status " + db);
    ASSERT_EQ(status.exit_code, 0) << status.out;
    EXPECT_NE(status.out.find("cp"), std::string::npos) << status.out;
    EXPECT_NE(status.out.find("small"), std::string::npos) << status.out;
}

TEST(RunCommand, ALogGetsProgressLinesAtTheLogInterval) {
    // Output that is not a terminal (here a pipe; a nohup log or a batch job in use) gets a
    // progress line per --log-interval, so a long task is not silent until it ends.
    const fs::path d = freshDir("log-interval");
    std::ofstream(d / "slow.toml") << "[campaign]\nname = \"slow\"\n[model]\nn = 256\n[run]\n"
                                      "equilibrate_strain = 0.5\nproduction_strain = 4\n[grid]\n"
                                      "nu = [0.64]\ngamma = [1e-3]\n";
    const Outcome o = sh("run " + (d / "slow.toml").string() + " --log-interval 0.2");
    EXPECT_EQ(o.exit_code, 0) << o.out;
    EXPECT_NE(o.out.find("progress [0/1 done, 1 running, 0 failed] strain"), std::string::npos)
        << o.out;
    EXPECT_EQ(o.out.find('\r'), std::string::npos) << "no live-line control characters in a log";
    // Each log line says when it was written.
    EXPECT_TRUE(std::regex_search(
        o.out,
        std::regex("\n20[0-9]{2}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z progress \\[")))
        << o.out;
    EXPECT_TRUE(std::regex_search(o.out, std::regex("Z done   linear nu=0.64 Gamma=0.001")))
        << o.out;
    const Outcome bad = sh("run " + (d / "slow.toml").string() + " --log-interval 0");
    EXPECT_EQ(bad.exit_code, 2) << bad.out;
}

namespace {

// The Gamma of each "start" line, in the order the tasks started.
std::vector<double> startedGammas(const std::string& out) {
    std::vector<double> gammas;
    const std::regex start("start  linear nu=[0-9.e+-]+ Gamma=([0-9.e+-]+) seed=");
    for (auto it = std::sregex_iterator(out.begin(), out.end(), start);
         it != std::sregex_iterator(); ++it)
        gammas.push_back(std::stod((*it)[1]));
    return gammas;
}

} // namespace

TEST(RunCommand, OrderStartsTheLongestOrTheShortestTasksFirst) {
    // Cost is N x steps, and steps = strain / (Gamma dt): the smaller Gamma, the longer the task.
    // The file lists them neither way, so both orders are seen to sort.
    const std::string toml = "[campaign]\nname = \"order\"\n[model]\nn = 256\n[run]\n"
                             "equilibrate_strain = 0.2\nproduction_strain = 0.4\n[grid]\n"
                             "nu = [0.62]\ngamma = [2e-2, 5e-2, 1e-2]\n";
    auto runWith = [&](const std::string& name, const std::string& flags) {
        const fs::path d = freshDir(name);
        std::ofstream(d / "c.toml") << toml;
        return std::make_pair(d, sh("run " + (d / "c.toml").string() + " --threads 1" + flags));
    };
    const auto [d1, shortest] = runWith("order-shortest", " --order shortest-first");
    ASSERT_EQ(shortest.exit_code, 0) << shortest.out;
    EXPECT_EQ(startedGammas(shortest.out), (std::vector<double>{5e-2, 2e-2, 1e-2})) << shortest.out;
    const auto [d2, longest] = runWith("order-longest", "");
    ASSERT_EQ(longest.exit_code, 0) << longest.out;
    EXPECT_EQ(startedGammas(longest.out), (std::vector<double>{1e-2, 2e-2, 5e-2})) << longest.out;
    // A misspelt order is refused before the database is created.
    const auto [d3, bad] = runWith("order-bad", " --order random");
    EXPECT_EQ(bad.exit_code, 2) << bad.out;
    EXPECT_NE(bad.out.find("--order"), std::string::npos) << bad.out;
    EXPECT_FALSE(fs::exists(d3 / "order.sqlite"));
}

// Several campaign files in one run: their open tasks are ordered together (ties in the order the
// files are named), each database gets its own results and one process row, and the progress
// lines name the database; with one --db for all, a task two campaigns share runs once.
TEST(RunCommand, SeveralCampaignFilesRunAsOneSweep) {
    const fs::path d = freshDir("several");
    auto write = [&](const std::string& name, const std::string& gammas) {
        return writeCampaign(d, name, gammas);
    };
    const std::string a = write("a", "1e-2, 5e-2"), b = write("b", "2e-2, 5e-2");
    const Outcome o = sh("run " + a + " " + b + " --threads 1 --order shortest-first");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    std::vector<std::string> started;
    const std::regex start("start  linear nu=0.62 Gamma=([0-9.e+-]+) seed=1 \\[([ab])\\]");
    for (auto it = std::sregex_iterator(o.out.begin(), o.out.end(), start);
         it != std::sregex_iterator(); ++it)
        started.push_back((*it)[1].str() + " " + (*it)[2].str());
    EXPECT_EQ(started, (std::vector<std::string>{"0.05 a", "0.05 b", "0.02 b", "0.01 a"})) << o.out;
    for (const char* db : {"a.sqlite", "b.sqlite"}) {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForReading(d / db);
        EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM task_results"), 2) << db;
        EXPECT_EQ(store.database().queryInt(
                      "SELECT count(*) FROM processes WHERE outcome = 'finished' AND command "
                      "LIKE '%a.toml %b.toml --threads 1%'"),
                  1)
            << db;
    }
    // Nothing left: a second run writes no process row and runs nothing.
    const Outcome again = sh("run " + a + " " + b);
    ASSERT_EQ(again.exit_code, 0) << again.out;
    EXPECT_EQ(again.out.find("start "), std::string::npos) << again.out;

    const Outcome shared = sh("run " + a + " " + b + " --db " + (d / "s.sqlite").string() +
                              " --threads 1 --order shortest-first");
    ASSERT_EQ(shared.exit_code, 0) << shared.out;
    EXPECT_EQ(std::regex_search(shared.out, std::regex("\\[")), false)
        << "one database: no labels\n"
        << shared.out;
    std::size_t starts = 0;
    for (std::size_t p = shared.out.find("start  "); p != std::string::npos;
         p = shared.out.find("start  ", p + 1))
        ++starts;
    EXPECT_EQ(starts, 3u) << shared.out;
    EXPECT_NE(shared.out.find("shared with a campaign above"), std::string::npos) << shared.out;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForReading(d / "s.sqlite");
        EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM task_results"), 3);
    }
    // The same campaign twice is run once; an edited file next to the text stored from before
    // would undo one another's tasks, and is refused with nothing written.
    const std::string s_db = (d / "s.sqlite").string();
    const Outcome twice = sh("run " + a + " " + a + " --db " + s_db);
    EXPECT_EQ(twice.exit_code, 0) << twice.out;
    EXPECT_EQ(lineCount(twice.out), 1) << twice.out;
    write("a", "1e-2, 5e-2, 3e-2");
    const Outcome edited = sh("resume " + a + " " + s_db + " --db " + s_db);
    EXPECT_EQ(edited.exit_code, 2) << edited.out;
    EXPECT_EQ(lineCount(edited.out), 1) << edited.out;
    EXPECT_NE(edited.out.find("campaign 'a' is also named by another target"), std::string::npos)
        << edited.out;
    jamsweep::ResultStore store = jamsweep::ResultStore::openForReading(d / "s.sqlite");
    EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM tasks"), 3);
    EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM processes"), 1);
}

// A task one campaign has failed for good (its max_attempts used) and another campaign of the
// same database still retries is not a failure of the run: if the retry succeeds the run exits 0.
TEST(RunCommand, AFailedTaskAnotherCampaignRetriesIsNotAFailureOfTheRun) {
    const fs::path d = freshDir("retried-elsewhere");
    const std::string a = writeCampaign(d, "a", "5e-2", "max_attempts = 1\n"),
                      b = writeCampaign(d, "b", "5e-2");
    const std::string db = (d / "s.sqlite").string();
    ASSERT_EQ(sh("run " + a + " " + b + " --db " + db + " --threads 1").exit_code, 0);
    auto failTheTask = [&] {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(db);
        store.database().exec(
            "DELETE FROM task_results; UPDATE tasks SET status = 'failed', error = 'x';"
            "INSERT INTO task_errors(task_id, attempt, error, at) SELECT id, 1, 'x', "
            "'2026-12-16T00:00:00Z' FROM tasks");
    };
    // Alone, a has used its one attempt: failed for good, exit 3, nothing run.
    failTheTask();
    const Outcome alone = sh("run " + a + " --db " + db + " --threads 1");
    EXPECT_EQ(alone.exit_code, 3) << alone.out;
    EXPECT_NE(alone.out.find("1 tasks, 0 done, 1 failed for good, 0 to run"), std::string::npos)
        << alone.out;
    // With b (3 attempts) it is retried, succeeds, and the run exits 0.
    const Outcome both = sh("run " + a + " " + b + " --db " + db + " --threads 1");
    EXPECT_EQ(both.exit_code, 0) << both.out;
    EXPECT_NE(both.out.find("campaign a: 1 tasks, 0 done, 0 failed for good, 1 to run (0 continue "
                            "from a checkpoint, 0 left running by a killed process, 1 retried), "
                            "1 of its failed tasks "
                            "retried under another campaign's max_attempts"),
              std::string::npos)
        << both.out;
    // The other way round b retries it before a sees it: a runs it as its own open task.
    failTheTask();
    const Outcome reversed = sh("run " + b + " " + a + " --db " + db + " --threads 1");
    EXPECT_EQ(reversed.exit_code, 0) << reversed.out;
    EXPECT_NE(reversed.out.find("campaign a: 1 tasks, 0 done, 0 failed for good, 1 to run"),
              std::string::npos)
        << reversed.out;
    jamsweep::ResultStore store = jamsweep::ResultStore::openForReading(db);
    EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM tasks WHERE status = 'done'"), 1);
    EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM task_results"), 1);
}

// The retry fails too (its run file's path is taken by a directory, so the task cannot write it):
// the task has then used the attempts of every campaign that holds it, and the run exits 3; a
// later run has nothing left to try and exits 3 again, without running it.
TEST(RunCommand, ARetryThatFailsAgainIsAFailureOfTheRun) {
    const fs::path d = freshDir("retry-fails");
    const std::string a = writeCampaign(d, "a", "5e-2", "max_attempts = 1\n"),
                      b = writeCampaign(d, "b", "5e-2", "max_attempts = 2\n");
    const std::string db = (d / "s.sqlite").string();
    ASSERT_EQ(sh("run " + a + " " + b + " --db " + db + " --threads 1").exit_code, 0);
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForWriting(db);
        store.database().exec(
            "DELETE FROM task_results; UPDATE tasks SET status = 'failed', error = 'x';"
            "INSERT INTO task_errors(task_id, attempt, error, at) SELECT id, 1, 'x', "
            "'2026-12-16T00:00:00Z' FROM tasks");
    }
    std::vector<fs::path> run_files;
    for (const auto& e : fs::directory_iterator(d / "s.runs"))
        if (e.path().extension() == ".h5") run_files.push_back(e.path());
    ASSERT_EQ(run_files.size(), 1u);
    fs::remove(run_files[0]);
    fs::create_directory(run_files[0]);
    const Outcome again = sh("run " + a + " " + b + " --db " + db + " --threads 1");
    EXPECT_EQ(again.exit_code, 3) << again.out;
    EXPECT_NE(again.out.find("1 of its failed tasks retried under another campaign's "
                             "max_attempts"),
              std::string::npos)
        << again.out;
    EXPECT_NE(again.out.find(run_files[0].filename().string()), std::string::npos)
        << "the error names the file: " << again.out;
    {
        jamsweep::ResultStore store = jamsweep::ResultStore::openForReading(db);
        EXPECT_EQ(store.database().queryInt(
                      "SELECT count(*) FROM tasks WHERE status = 'failed' AND attempts = 2"),
                  1);
        EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM task_errors"), 2);
        EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM task_results"), 0);
    }
    const Outcome later = sh("run " + a + " " + b + " --db " + db + " --threads 1");
    EXPECT_EQ(later.exit_code, 3) << later.out;
    EXPECT_NE(later.out.find("campaign b: 1 tasks, 0 done, 1 failed for good, 0 to run"),
              std::string::npos)
        << later.out;
    EXPECT_NE(later.out.find("nothing to run: the tasks left have failed for good"),
              std::string::npos)
        << later.out;
    jamsweep::ResultStore store = jamsweep::ResultStore::openForReading(db);
    EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM task_errors"), 2) << "not run again";
}

// A misspelt command is named, with the commands there are (CLI11 said "A subcommand is
// required", and `combine --help` printed the top-level help with exit 0).
TEST(Cli, AMisspeltCommandIsNamedWithTheCommandsThereAre) {
    for (const char* args : {"combine", "querry x.sqlite", "combine --help"}) {
        const Outcome o = sh(args);
        EXPECT_TRUE(isRefusal(o, 2, "unknown command '")) << args;
        EXPECT_NE(o.out.find("query, fit, invert, report"), std::string::npos) << o.out;
    }
    EXPECT_EQ(sh("query --help").exit_code, 0);
}

// An unknown option is named even where a required argument is missing too (CLI11 checks those
// first: `run --bogus` said "files is required"), before the command too; a value that begins
// with '-' is the option's, not an unknown option.
TEST(Cli, AnUnknownOptionIsNamedBeforeAMissingArgument) {
    for (const char* args :
         {"run --bogus", "resume --threads 2 -x", "slurm --bogus=1", "--bogus", "--threads 4 run"})
        EXPECT_TRUE(isRefusal(sh(args), 2, "The following argument was not expected: -")) << args;
    for (const char* args : {"run --threads 2", "run --db -x.sqlite"})
        EXPECT_TRUE(isRefusal(sh(args), 2, "files is required")) << args;
}

// The commands status suggests are shell words: a campaign in a directory with a space (and a
// quote) is quoted, and the suggestion pasted back into a shell runs it.
TEST(StatusCommand, TheCommandItSuggestsRunsAsPastedForAPathWithASpace) {
    const fs::path d = freshDir("status-space") / "my dir's";
    fs::create_directories(d);
    const std::string file = writeCampaign(d, "spaced", "5e-2");
    const Outcome o = sh("status '" + std::regex_replace(file, std::regex("'"), "'\\''") + "'");
    ASSERT_EQ(o.exit_code, 0) << o.out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(o.out, m, std::regex("`jamsweep (run [^`]+)` starts it")))
        << o.out;
    EXPECT_NE(m[1].str().find("'\\''"), std::string::npos) << m[1];
    const Outcome ran = sh(m[1].str() + " --threads 1");
    EXPECT_EQ(ran.exit_code, 0) << m[1] << ": " << ran.out;
    EXPECT_TRUE(fs::exists(d / "spaced.sqlite"));
}
