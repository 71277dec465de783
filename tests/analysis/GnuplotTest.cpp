// gnuplot is run, not linked: every way it can fail to run reaches the report as a message that
// names the cause, and no log of ours is left behind. Fake programs (shell scripts) stand in for a
// gnuplot that is broken; the real one (scripts/install-deps.sh installs it) draws and fails.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "analysis/Gnuplot.hpp"
#include "engine/Error.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
    const fs::path dir =
        fs::temp_directory_path() / ("jamsweep-gnuplot-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

fs::path writeProgram(const fs::path& dir, const std::string& name, const std::string& body) {
    const fs::path p = dir / name;
    std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
    fs::permissions(p, fs::perms::owner_all);
    return p;
}

fs::path writeFile(const fs::path& p, const std::string& text) {
    std::ofstream(p) << text;
    return p;
}

std::size_t entries(const fs::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir))
        ++n;
    return n;
}

// Sets TMPDIR for one test and restores it.
class TmpDir {
public:
    explicit TmpDir(const std::string& value) {
        if (const char* old = std::getenv("TMPDIR")) m_old = old;
        ::setenv("TMPDIR", value.c_str(), 1);
    }
    ~TmpDir() {
        if (m_old)
            ::setenv("TMPDIR", m_old->c_str(), 1);
        else
            ::unsetenv("TMPDIR");
    }
    TmpDir(const TmpDir&) = delete;
    TmpDir& operator=(const TmpDir&) = delete;

private:
    std::optional<std::string> m_old;
};

std::string runFailure(const fs::path& program, const fs::path& script) {
    try {
        analysis::runGnuplot(program, script);
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::RunFailed) << e.what();
        return e.what();
    }
    ADD_FAILURE() << program << " on " << script << " did not fail";
    return "";
}

} // namespace

TEST(Gnuplot, AProgramNotFoundIsNamedWithThePackage) {
    const auto probe = analysis::findGnuplot("jamsweep-no-such-gnuplot");
    EXPECT_FALSE(probe.program);
    EXPECT_NE(probe.problem.find("jamsweep-no-such-gnuplot not found on PATH"), std::string::npos)
        << probe.problem;
    EXPECT_NE(probe.problem.find("apt-get install gnuplot-nox"), std::string::npos);

    const fs::path dir = freshDir("notexec");
    const fs::path plain = writeFile(dir / "gnuplot", "not a program\n");
    fs::permissions(plain, fs::perms::owner_read | fs::perms::owner_write);
    const auto not_executable = analysis::findGnuplot(plain.string());
    EXPECT_FALSE(not_executable.program) << "a file without execute permission is not a program";
    fs::remove_all(dir);
}

TEST(Gnuplot, AGnuplotWithoutPngIsRefusedWithItsOwnMessageAndNoLogLeft) {
    const fs::path dir = freshDir("nopng");
    const fs::path tmp = dir / "tmp";
    fs::create_directories(tmp);
    const fs::path fake = writeProgram(
        dir, "gnuplot", "echo 'unknown or ambiguous terminal type'; echo more; exit 1");
    const TmpDir env(tmp.string());
    const auto probe = analysis::findGnuplot(fake.string());
    EXPECT_FALSE(probe.program);
    EXPECT_EQ(probe.problem, fake.string() + " cannot draw PNG (set terminal pngcairo failed: "
                                             "unknown or ambiguous terminal type)");
    EXPECT_EQ(entries(tmp), 0u) << "the probe's log is removed";
    fs::remove_all(dir);
}

TEST(Gnuplot, TheProbeRunsWithoutATemporaryDirectory) {
    const fs::path dir = freshDir("notmp");
    // The fake checks that it was asked for the PNG terminal, and succeeds only then.
    const fs::path fake =
        writeProgram(dir, "gnuplot", "[ \"$1\" = -e ] && [ \"$2\" = 'set terminal pngcairo' ]");
    const TmpDir env((dir / "no-such-directory").string());
    const auto probe = analysis::findGnuplot(fake.string());
    ASSERT_TRUE(probe.program) << probe.problem;
    EXPECT_EQ(*probe.program, fake);
    EXPECT_EQ(entries(dir), 1u);
    fs::remove_all(dir);
}

TEST(Gnuplot, AProgramThatCannotRunIsNamedNotReportedAsAnEmptyFailure) {
    const fs::path dir = freshDir("cannotrun");
    const fs::path script = writeFile(dir / "fig.gp", "plot x\n");
    const fs::path ok = writeProgram(dir, "ok", "exit 0");
    // The log cannot be opened: a directory has its name (and is not removed: it is not ours).
    fs::create_directories(dir / "fig.gp.log");
    const std::string no_log = runFailure(ok, script);
    EXPECT_NE(no_log.find("gnuplot failed on fig.gp: cannot run " + ok.string()), std::string::npos)
        << no_log;
    EXPECT_NE(no_log.find("Is a directory"), std::string::npos) << no_log;
    EXPECT_TRUE(fs::is_directory(dir / "fig.gp.log"));
    fs::remove(dir / "fig.gp.log");

    // Not an executable format: the exec fails, and the log it opened is removed.
    const fs::path junk = dir / "junk";
    writeFile(junk, std::string("\x7f"
                                "ELF garbage",
                                12));
    fs::permissions(junk, fs::perms::owner_all);
    const std::string bad_exec = runFailure(junk, script);
    EXPECT_NE(bad_exec.find("cannot run " + junk.string()), std::string::npos) << bad_exec;
    EXPECT_NE(bad_exec.find("Exec format error"), std::string::npos) << bad_exec;

    const fs::path killed = writeProgram(dir, "killed", "kill -9 $$");
    EXPECT_NE(runFailure(killed, script).find(killed.string() + " was killed by signal 9"),
              std::string::npos);

    const fs::path silent = writeProgram(dir, "silent", "exit 3");
    EXPECT_NE(runFailure(silent, script).find("fig.gp: exit status 3, and no message"),
              std::string::npos);

    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_NE(e.path().extension(), ".log") << e.path();
    fs::remove_all(dir);
}

TEST(Gnuplot, RealGnuplotDrawsInTheScriptsDirectoryAndReportsItsOwnError) {
    const auto probe = analysis::findGnuplot();
    ASSERT_TRUE(probe.program) << probe.problem << " (scripts/install-deps.sh installs it)";
    // A quote in the directory's name: gnuplot's `cd '...'` doubles it.
    const fs::path dir = freshDir("real") / "it's here";
    fs::create_directories(dir);
    const fs::path good = writeFile(
        dir / "good.gp", "set terminal pngcairo size 200,150\nset output 'good.png'\nplot x\n");
    analysis::runGnuplot(*probe.program, good);
    EXPECT_GT(fs::file_size(dir / "good.png"), 100u) << "the PNG is written beside its script";

    const fs::path bad = writeFile(dir / "bad.gp", "set terminal pngcairo\nset output "
                                                   "'bad.png'\nplot nosuchfunction(x)\n");
    const std::string what = runFailure(*probe.program, bad);
    EXPECT_NE(what.find("gnuplot failed on bad.gp: "), std::string::npos) << what;
    EXPECT_NE(what.find("undefined function: nosuchfunction"), std::string::npos) << what;
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_NE(e.path().extension(), ".log") << e.path();
    fs::remove_all(dir.parent_path());
}
