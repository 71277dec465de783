// The header as this store reads it without SQLite, against what SQLite itself says of the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "StoreTestFiles.hpp"
#include "store/Database.hpp"
#include "store/DatabaseHeader.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

TEST(DatabaseHeader, AgreesWithSqliteOnTheVersionTheApplicationAndTheJournal) {
    const fs::path dir = test::freshStoreDir("header");
    for (const bool wal : {false, true}) {
        const fs::path p = dir / (wal ? "wal.sqlite" : "rollback.sqlite");
        std::int64_t app = 0, version = 0;
        {
            sql::Database d(p, sql::Database::Mode::ReadWriteCreate);
            if (wal) d.exec("PRAGMA journal_mode = WAL;");
            // Values with every byte set, so that the byte order shows.
            d.exec("PRAGMA application_id = -2023406815; PRAGMA user_version = 16909060;"
                   "CREATE TABLE x(a);");
            app = d.queryInt("PRAGMA application_id");
            version = d.queryInt("PRAGMA user_version");
        }
        const auto h = readDatabaseHeader(p);
        ASSERT_TRUE(h) << p;
        EXPECT_TRUE(h->sqlite);
        EXPECT_EQ(h->wal, wal) << p;
        EXPECT_EQ(static_cast<std::int32_t>(h->application_id), app);
        EXPECT_EQ(h->user_version, static_cast<std::uint32_t>(version));
        EXPECT_EQ(h->user_version, 0x01020304u);
    }
    std::ofstream(dir / "short.sqlite") << "SQLite format 3";
    EXPECT_FALSE(readDatabaseHeader(dir / "short.sqlite")) << "shorter than a header";
    EXPECT_FALSE(readDatabaseHeader(dir / "missing.sqlite"));
    std::ofstream(dir / "text.sqlite") << std::string(200, 'x');
    const auto text = readDatabaseHeader(dir / "text.sqlite");
    ASSERT_TRUE(text);
    EXPECT_FALSE(text->sqlite);
    fs::remove_all(dir);
}
