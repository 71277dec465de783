// The claim on a database's run-file directory: two databases cannot both write one directory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "StoreTestFiles.hpp"
#include "engine/Error.hpp"
#include "store/ProcessLock.hpp"
#include "store/RunsDirectory.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

void touch(const fs::path& p, const std::string& text = "x") {
    std::ofstream(p) << text;
}

// What a stamp naming this database holds.
std::string stampOf(const fs::path& database) {
    return fs::weakly_canonical(database).string() + "\n";
}

std::string stamp(const fs::path& database) {
    return test::readBytes(runsDirectoryStamp(database));
}

// The claim's error, or "" when it is taken.
std::string refusal(const fs::path& database) {
    try {
        claimRunsDirectory(database);
        return "";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Storage);
        return e.what();
    }
}

} // namespace

TEST(RunsDirectory, IsTheStemsDirectoryBesideTheDatabase) {
    EXPECT_EQ(runsDirectoryOf("/d/a.sqlite"), fs::path("/d/a.runs"));
    EXPECT_EQ(runsDirectoryOf("rel/a.db"), fs::path("rel/a.runs"));
    EXPECT_EQ(runsDirectoryOf("a.b.sqlite"), fs::path("a.b.runs"));
    EXPECT_EQ(runsDirectoryStamp("/d/a.sqlite"), fs::path("/d/a.runs/.database"));
}

TEST(RunsDirectory, AClaimWritesTheStampAndKeepsItForTheSameDatabase) {
    const fs::path d = test::freshStoreDir("runs-claim");
    claimRunsDirectory(d / "a.sqlite"); // the database need not exist yet
    ASSERT_TRUE(fs::is_directory(d / "a.runs"));
    EXPECT_EQ(stamp(d / "a.sqlite"), stampOf(d / "a.sqlite"));
    touch(d / "a.sqlite");
    touch(d / "a.runs" / "task.h5", "run");
    claimRunsDirectory(d / "a.sqlite");
    EXPECT_EQ(stamp(d / "a.sqlite"), stampOf(d / "a.sqlite"));
    EXPECT_EQ(test::readBytes(d / "a.runs" / "task.h5"), "run") << "a claim touches no run file";
    // A name for the same file is the same database, and the stamp is kept.
    fs::create_symlink(d / "a.sqlite", d / "a.db");
    EXPECT_EQ(refusal(d / "a.db"), "");
    EXPECT_EQ(stamp(d / "a.sqlite"), stampOf(d / "a.sqlite"));
    // A directory without a stamp (written before there were stamps) is claimed; so is one whose
    // stamp holds the bare file name (as on 2026-12-16), which is written again absolute.
    fs::create_directories(d / "old.runs");
    claimRunsDirectory(d / "old.sqlite");
    EXPECT_EQ(stamp(d / "old.sqlite"), stampOf(d / "old.sqlite"));
    touch(d / "old.sqlite");
    touch(d / "old.runs" / ".database", "old.sqlite\n");
    EXPECT_EQ(refusal(d / "old.sqlite"), "");
    EXPECT_EQ(stamp(d / "old.sqlite"), stampOf(d / "old.sqlite"));
    for (const auto& e : fs::directory_iterator(d / "old.runs"))
        EXPECT_EQ(e.path().filename(), ".database") << "no temporary left: " << e.path();
}

TEST(RunsDirectory, AnotherDatabaseOfTheSameStemIsRefusedWhileTheFirstExists) {
    const fs::path d = test::freshStoreDir("runs-other");
    touch(d / "a.sqlite");
    claimRunsDirectory(d / "a.sqlite");
    touch(d / "a.db");
    const std::string why = refusal(d / "a.db");
    EXPECT_NE(why.find("holds the run files of " + fs::weakly_canonical(d / "a.sqlite").string()),
              std::string::npos)
        << why;
    EXPECT_NE(why.find("rename one of the two databases"), std::string::npos) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << "one line";
    EXPECT_THROW(checkRunsDirectories({d / "a.db"}), Error) << "the check says so without a claim";
    EXPECT_EQ(stamp(d / "a.sqlite"), stampOf(d / "a.sqlite")) << "the stamp is kept";
    EXPECT_NE(refusal(d / "a.sqlite3"), "") << "a database not yet created is refused the same";
    // The old bare-name stamp names a.sqlite beside the directory just the same.
    touch(d / "a.runs" / ".database", "a.sqlite\n");
    EXPECT_NE(refusal(d / "a.db"), "");
    // Once a.sqlite is gone (renamed away with its directory left, or deleted), a.db takes it.
    fs::rename(d / "a.sqlite", d / "b.sqlite");
    EXPECT_NO_THROW(checkRunsDirectories({d / "a.db"}));
    EXPECT_EQ(refusal(d / "a.db"), "");
    EXPECT_EQ(stamp(d / "a.db"), stampOf(d / "a.db"));
    EXPECT_NE(refusal(d / "a.sqlite3"), "") << "and now a.db holds it";
}

// A database whose file is not there yet but whose process holds its lock (between taking the
// lock and creating the database) is alive.
TEST(RunsDirectory, ADatabaseNotYetCreatedButLockedKeepsItsClaim) {
    const fs::path d = test::freshStoreDir("runs-locked");
    {
        const ProcessLock lock(d / "a.sqlite");
        claimRunsDirectory(d / "a.sqlite");
        EXPECT_FALSE(fs::exists(d / "a.sqlite"));
        EXPECT_NE(refusal(d / "a.db"), "");
    }
    EXPECT_EQ(refusal(d / "a.db"), "") << "lock released and no file: gone";
}

// cp a.sqlite b.sqlite; cp -r a.runs b.runs: b.runs's stamp names a.sqlite, which uses a.runs.
TEST(RunsDirectory, ACopiedDirectorysStampIsTakenOver) {
    const fs::path d = test::freshStoreDir("runs-copy");
    touch(d / "a.sqlite");
    claimRunsDirectory(d / "a.sqlite");
    fs::copy_file(d / "a.sqlite", d / "b.sqlite");
    fs::copy(d / "a.runs", d / "b.runs");
    EXPECT_EQ(stamp(d / "b.sqlite"), stampOf(d / "a.sqlite"));
    EXPECT_EQ(refusal(d / "b.sqlite"), "");
    EXPECT_EQ(stamp(d / "b.sqlite"), stampOf(d / "b.sqlite"));
    EXPECT_EQ(stamp(d / "a.sqlite"), stampOf(d / "a.sqlite"));
}

// Two databases in two directories whose .runs are links to one scratch directory.
TEST(RunsDirectory, TwoDatabasesLinkedToOneScratchDirectoryAreRefused) {
    const fs::path d = test::freshStoreDir("runs-scratch");
    fs::create_directories(d / "scratch");
    fs::create_directories(d / "one");
    fs::create_directories(d / "two");
    fs::create_directory_symlink(d / "scratch", d / "one" / "c.runs");
    fs::create_directory_symlink(d / "scratch", d / "two" / "c.runs");
    touch(d / "one" / "c.sqlite");
    touch(d / "two" / "c.sqlite");
    claimRunsDirectory(d / "one" / "c.sqlite");
    EXPECT_NE(refusal(d / "two" / "c.sqlite"), "");
    EXPECT_THROW(checkRunsDirectories({d / "one" / "c.sqlite", d / "two" / "c.sqlite"}), Error);
}

TEST(RunsDirectory, TwoDatabasesOfOneDirectoryInOneCheckAreRefused) {
    const fs::path d = test::freshStoreDir("runs-pair");
    try {
        checkRunsDirectories({d / "a.sqlite", d / "b.sqlite", d / "a.db"});
        ADD_FAILURE() << "a.sqlite and a.db were let share a.runs";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Storage);
        EXPECT_NE(std::string(e.what()).find("would share the run files' directory"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(fs::exists(d / "a.runs")) << "a check creates nothing";
    touch(d / "a.sqlite");
    fs::create_symlink(d / "a.sqlite", d / "a.db");
    EXPECT_NO_THROW(checkRunsDirectories({d / "a.sqlite", d / "a.db", d / "b.sqlite"}))
        << "two names of one database";
}

TEST(RunsDirectory, ADirectoryThatCannotBeMadeIsAStorageError) {
    const fs::path d = test::freshStoreDir("runs-blocked");
    touch(d / "a.runs"); // a file where the directory should be
    EXPECT_NE(refusal(d / "a.sqlite"), "");
    EXPECT_EQ(test::readBytes(d / "a.runs"), "x");
}
