// The claim on a database's run-file directory: two databases of one stem cannot both write it.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "StoreTestFiles.hpp"
#include "engine/Error.hpp"
#include "store/RunsDirectory.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

void touch(const fs::path& p, const std::string& text = "x") {
    std::ofstream(p) << text;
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
    EXPECT_EQ(test::readBytes(d / "a.runs" / ".database"), "a.sqlite\n");
    touch(d / "a.sqlite");
    touch(d / "a.runs" / "task.h5", "run");
    claimRunsDirectory(d / "a.sqlite");
    EXPECT_EQ(test::readBytes(d / "a.runs" / ".database"), "a.sqlite\n");
    EXPECT_EQ(test::readBytes(d / "a.runs" / "task.h5"), "run") << "a claim touches no run file";
    // An existing directory without a stamp (written before there were stamps) is claimed.
    fs::create_directories(d / "old.runs");
    claimRunsDirectory(d / "old.sqlite");
    EXPECT_EQ(test::readBytes(d / "old.runs" / ".database"), "old.sqlite\n");
    // A name for the same file is the same database.
    fs::create_symlink(d / "a.sqlite", d / "a.db");
    EXPECT_NO_THROW(claimRunsDirectory(d / "a.db"));
}

TEST(RunsDirectory, AnotherDatabaseOfTheSameStemIsRefusedWhileTheFirstExists) {
    const fs::path d = test::freshStoreDir("runs-other");
    touch(d / "a.sqlite");
    claimRunsDirectory(d / "a.sqlite");
    touch(d / "a.db");
    try {
        claimRunsDirectory(d / "a.db");
        ADD_FAILURE() << "a.db took a.sqlite's run files";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Storage);
        const std::string what = e.what();
        EXPECT_NE(what.find("holds the run files of " + (d / "a.sqlite").string()),
                  std::string::npos)
            << what;
        EXPECT_NE(what.find("rename one of the two databases"), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << "one line";
    }
    EXPECT_EQ(test::readBytes(d / "a.runs" / ".database"), "a.sqlite\n") << "the stamp is kept";
    // A database not yet created is refused the same.
    EXPECT_THROW(claimRunsDirectory(d / "a.sqlite3"), Error);
    // Once a.sqlite is gone (renamed away with its directory left, or deleted), a.db takes it.
    fs::rename(d / "a.sqlite", d / "b.sqlite");
    claimRunsDirectory(d / "a.db");
    EXPECT_EQ(test::readBytes(d / "a.runs" / ".database"), "a.db\n");
    EXPECT_FALSE(fs::exists(d / "a.runs" / ".database.tmp"));
    EXPECT_THROW(claimRunsDirectory(d / "a.sqlite3"), Error) << "and now a.db holds it";
}

TEST(RunsDirectory, ADirectoryThatCannotBeMadeIsAStorageError) {
    const fs::path d = test::freshStoreDir("runs-blocked");
    touch(d / "a.runs"); // a file where the directory should be
    try {
        claimRunsDirectory(d / "a.sqlite");
        ADD_FAILURE() << "claimed a file";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Storage);
    }
    EXPECT_EQ(test::readBytes(d / "a.runs"), "x");
}
