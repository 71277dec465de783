// The processes table (schema 3; the machine column from 4): real version-2 and version-3 files
// migrated to it, the rows a process writes, and the wall time added up from them.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "StoreTestFiles.hpp"
#include "engine/Error.hpp"
#include "store/ProcessLog.hpp"
#include "store/ProcessRecord.hpp"
#include "store/ResultReader.hpp"
#include "store/ResultStore.hpp"
#include "store/UtcTime.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

using test::readBytes;
using test::schemaText;

// The committed dump of a database jamsweep 73aa059 (schema 2) wrote.
// A database from the dump of one an earlier build wrote (tests/store/data/).
void writeDatabaseFromDump(const fs::path& db, const std::string& dump_name) {
    const std::string dump = readBytes(fs::path(JAMSWEEP_TEST_DATA_DIR) / dump_name);
    if (dump.empty()) throw std::runtime_error("tests/store/data/" + dump_name + " is missing");
    sql::Database d(db, sql::Database::Mode::ReadWriteCreate);
    d.exec(dump);
}

void writeV2Database(const fs::path& db) {
    writeDatabaseFromDump(db, "v2-73aa059.sql");
}

ProcessEntry entry(const std::string& start, const std::string& last,
                   std::optional<std::string> end = std::nullopt) {
    ProcessEntry e;
    e.started_at = start;
    e.last_seen_at = last;
    e.ended_at = std::move(end);
    return e;
}

} // namespace

TEST(ProcessRecord, AVersion2DatabaseIsMigratedInPlaceAndKeepsItsResults) {
    const fs::path dir = test::freshStoreDir("migrate-v2");
    writeV2Database(dir / "old.sqlite");
    double sigma = 0;
    {
        sql::Database d(dir / "old.sqlite", sql::Database::Mode::ReadOnly);
        ASSERT_EQ(d.queryInt("PRAGMA user_version"), 2);
        auto st = d.prepare("SELECT sigma FROM results");
        ASSERT_TRUE(st.step());
        sigma = st.getDouble(0);
    }
    {
        ResultStore store = ResultStore::openForWriting(dir / "old.sqlite");
        EXPECT_EQ(store.schemaVersion(), kSchemaVersion);
        sql::Database& d = store.database();
        EXPECT_EQ(d.queryInt("PRAGMA user_version"), kSchemaVersion);
        EXPECT_EQ(d.queryInt("SELECT value FROM meta WHERE key = 'schema_version'"),
                  kSchemaVersion);
        EXPECT_EQ(d.queryInt("SELECT count(*) FROM processes"), 0);
        auto st = d.prepare("SELECT sigma, campaign FROM results");
        ASSERT_TRUE(st.step());
        EXPECT_EQ(st.getDouble(0), sigma);
        EXPECT_EQ(st.getText(1), "v2");
        EXPECT_EQ(store.status().at(0).done, 1);
    }
    // a migrated file and a new one have the same schema
    { ResultStore fresh = ResultStore::openForWriting(dir / "new.sqlite"); }
    sql::Database a(dir / "old.sqlite", sql::Database::Mode::ReadOnly),
        b(dir / "new.sqlite", sql::Database::Mode::ReadOnly);
    EXPECT_EQ(schemaText(a), schemaText(b));
}

// Schema 4 adds the machine: a real version-3 file keeps its process row (machine unknown) and
// gets the column, with the same schema as a new file; read-only it is left as it is and its row
// reads back without a machine.
TEST(ProcessRecord, AVersion3DatabaseGetsTheMachineColumnAndKeepsItsProcesses) {
    const fs::path dir = test::freshStoreDir("migrate-v3");
    writeDatabaseFromDump(dir / "old.sqlite", "v3-7bf0960.sql");
    const std::string before = readBytes(dir / "old.sqlite");
    {
        ResultStore store = ResultStore::openForReading(dir / "old.sqlite");
        EXPECT_EQ(store.schemaVersion(), 3);
        const auto rows = listProcesses(store);
        ASSERT_EQ(rows.size(), 1u);
        EXPECT_EQ(rows[0].code_version, "7bf0960");
        EXPECT_EQ(rows[0].outcome, std::optional<std::string>("finished"));
        EXPECT_FALSE(rows[0].machine);
    }
    EXPECT_EQ(readBytes(dir / "old.sqlite"), before);
    {
        ResultStore store = ResultStore::openForWriting(dir / "old.sqlite");
        EXPECT_EQ(store.schemaVersion(), kSchemaVersion);
        EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM results"), 1);
        ProcessInfo info;
        info.machine = "Test CPU @ 1 GHz, 3 CPUs";
        ProcessRecord record(store, info);
        record.finish(ProcessOutcome::Finished);
        const auto rows = listProcesses(store);
        ASSERT_EQ(rows.size(), 2u);
        EXPECT_FALSE(rows[0].machine);
        EXPECT_EQ(rows[0].command, "jamsweep-7bf0960 run v3.toml --threads 1");
        EXPECT_EQ(rows[1].machine, std::optional<std::string>("Test CPU @ 1 GHz, 3 CPUs"));
    }
    { ResultStore fresh = ResultStore::openForWriting(dir / "new.sqlite"); }
    sql::Database a(dir / "old.sqlite", sql::Database::Mode::ReadOnly),
        b(dir / "new.sqlite", sql::Database::Mode::ReadOnly);
    EXPECT_EQ(schemaText(a), schemaText(b));
}

// Schema 5 adds the tasks' CPU time: a real version-4 file (a finished task, and one
// interrupted after 5 s) gets the column, NULL for both, and the interrupted one stays unknown
// when it finishes now (its first segment was not measured); read-only it is left as it is and
// has no rates; the migrated schema is a new file's.
TEST(ProcessRecord, AVersion4DatabaseGetsTheCpuTimeColumnUnknownForItsTasks) {
    const fs::path dir = test::freshStoreDir("migrate-v4");
    writeDatabaseFromDump(dir / "old.sqlite", "v4-433ca33.sql");
    const std::string before = readBytes(dir / "old.sqlite");
    {
        ResultStore store = ResultStore::openForReading(dir / "old.sqlite");
        EXPECT_EQ(store.schemaVersion(), 4);
        EXPECT_TRUE(store.recentFinishedTaskTimes(5).empty());
        ASSERT_EQ(store.status().size(), 1u);
        EXPECT_EQ(store.status()[0].law, "linear");
        EXPECT_EQ(store.status()[0].pending, 1);
        // its results read with the Sigma-Pi correlation unknown (the column is new in 6)
        const auto records = readResults(store);
        ASSERT_EQ(records.size(), 1u);
        EXPECT_TRUE(std::isnan(records[0].sigma_pi_corr));
    }
    EXPECT_EQ(readBytes(dir / "old.sqlite"), before);
    {
        ResultStore store = ResultStore::openForWriting(dir / "old.sqlite");
        EXPECT_EQ(store.schemaVersion(), kSchemaVersion);
        EXPECT_EQ(store.database().queryInt(
                      "SELECT count(*) FROM tasks WHERE cpu_s IS NULL AND wall_s > 0"),
                  2);
        const std::int64_t pending =
            store.database().queryInt("SELECT id FROM tasks WHERE status = 'pending'");
        store.markRunning(pending, "host", "v5");
        SimulationResult r;
        for (auto& e : r.estimates)
            e.mean = 1.0, e.error = 0.1, e.effective_samples = 10, e.samples = 100;
        r.strain = 0.3;
        store.markDone(pending, r, 1.0, 1.0);
        EXPECT_EQ(store.database().queryInt("SELECT count(*) FROM tasks WHERE cpu_s IS NULL"), 2);
        EXPECT_TRUE(store.recentFinishedTaskTimes(5).empty());
        EXPECT_EQ(listProcesses(store).size(), 1u);
    }
    { ResultStore fresh = ResultStore::openForWriting(dir / "new.sqlite"); }
    sql::Database a(dir / "old.sqlite", sql::Database::Mode::ReadOnly),
        b(dir / "new.sqlite", sql::Database::Mode::ReadOnly);
    EXPECT_EQ(schemaText(a), schemaText(b));
}

TEST(ProcessRecord, AVersion2DatabaseReadOnlyIsLeftAsItIsAndHasNoProcesses) {
    const fs::path db = test::freshStoreDir("readv2") / "old.sqlite";
    writeV2Database(db);
    const std::string before = readBytes(db);
    {
        ResultStore store = ResultStore::openForReading(db);
        EXPECT_EQ(store.schemaVersion(), 2);
        EXPECT_TRUE(listProcesses(store).empty());
        // a record against a store that cannot hold it writes nothing
        ProcessRecord record(store, ProcessInfo{});
        record.beat();
        record.finish(ProcessOutcome::Finished);
        EXPECT_EQ(record.id(), 0);
    }
    EXPECT_EQ(readBytes(db), before);
}

TEST(ProcessRecord, ARowIsOpenedAdvancedAndClosed) {
    const fs::path db = test::freshStoreDir("process-rows") / "p.sqlite";
    ResultStore store = ResultStore::openForWriting(db);
    ProcessInfo info;
    info.host = "node7";
    info.code_version = "v-test";
    info.pid = 4242;
    info.threads = 3;
    info.command = "run x.toml --threads 3";
    {
        ProcessRecord record(store, info, /*heartbeat_s=*/0.0);
        auto rows = listProcesses(store);
        ASSERT_EQ(rows.size(), 1u);
        EXPECT_EQ(rows[0].host, "node7");
        EXPECT_EQ(rows[0].code_version, "v-test");
        EXPECT_EQ(rows[0].pid, 4242);
        EXPECT_EQ(rows[0].threads, 3);
        EXPECT_EQ(rows[0].command, "run x.toml --threads 3");
        EXPECT_EQ(rows[0].started_at, rows[0].last_seen_at);
        EXPECT_FALSE(rows[0].ended_at);
        EXPECT_FALSE(rows[0].outcome);
        // timestamps are to the second
        std::this_thread::sleep_for(std::chrono::milliseconds(1100));
        record.beat();
        rows = listProcesses(store);
        EXPECT_GT(*parseUtc(rows[0].last_seen_at), *parseUtc(rows[0].started_at));
        EXPECT_FALSE(rows[0].ended_at);
        record.finish(ProcessOutcome::Interrupted);
        rows = listProcesses(store);
        ASSERT_TRUE(rows[0].ended_at && rows[0].outcome);
        EXPECT_EQ(*rows[0].outcome, "interrupted");
        EXPECT_EQ(*rows[0].ended_at, rows[0].last_seen_at);
        record.finish(ProcessOutcome::Finished); // once closed, closed
    }
    EXPECT_EQ(*listProcesses(store).at(0).outcome, "interrupted");
    // one an exception unwinds past is closed as failed
    try {
        ProcessRecord record(store, info);
        throw Error(ErrorCode::InvalidInput, "boom");
    } catch (const Error&) {
    }
    const auto rows = listProcesses(store);
    ASSERT_EQ(rows.size(), 2u);
    ASSERT_TRUE(rows[1].outcome);
    EXPECT_EQ(*rows[1].outcome, "failed");
    // a row left open (its process was killed) is closed by the next process, at its last
    // heartbeat, with no outcome
    store.database().exec("INSERT INTO processes(host, pid, code_version, threads, command, "
                          "started_at, last_seen_at) VALUES ('h', 1, 'v', 1, 'run', "
                          "'2026-12-14T01:00:00Z', '2026-12-14T01:07:00Z')");
    {
        ProcessRecord next(store, info);
        const auto now = listProcesses(store);
        ASSERT_EQ(now.size(), 4u);
        const auto killed =
            std::find_if(now.begin(), now.end(), [](const ProcessEntry& p) { return p.pid == 1; });
        ASSERT_NE(killed, now.end());
        ASSERT_TRUE(killed->ended_at);
        EXPECT_EQ(*killed->ended_at, "2026-12-14T01:07:00Z");
        EXPECT_FALSE(killed->outcome);
        EXPECT_EQ(wallTimeSeconds({*killed}), 420.0);
        next.finish(ProcessOutcome::Finished);
    }
    // a heartbeat interval keeps beats from writing more often than it
    ProcessRecord slow(store, info, /*heartbeat_s=*/3600.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    slow.beat();
    const auto after = listProcesses(store);
    EXPECT_EQ(after.back().last_seen_at, after.back().started_at);
}

TEST(ProcessLog, WallTimeIsTheUnionOfTheProcessesTimes) {
    EXPECT_EQ(wallTimeSeconds({}), 0.0);
    // one process of an hour
    EXPECT_EQ(wallTimeSeconds(
                  {entry("2026-12-14T01:00:00Z", "2026-12-14T02:00:00Z", "2026-12-14T02:00:00Z")}),
              3600.0);
    // killed: it counts to its last heartbeat
    EXPECT_EQ(wallTimeSeconds({entry("2026-12-14T01:00:00Z", "2026-12-14T01:10:00Z")}), 600.0);
    // side by side (overlapping, and one inside another) they count once; a gap does not count
    EXPECT_EQ(wallTimeSeconds({
                  entry("2026-12-14T01:00:00Z", "x", "2026-12-14T02:00:00Z"),
                  entry("2026-12-14T01:30:00Z", "x", "2026-12-14T02:30:00Z"),
                  entry("2026-12-14T01:40:00Z", "x", "2026-12-14T01:50:00Z"),
                  entry("2026-12-14T04:00:00Z", "2026-12-14T04:20:00Z"),
              }),
              90 * 60.0 + 20 * 60.0);
    // across midnight and a month end; unreadable rows are skipped
    EXPECT_EQ(wallTimeSeconds({entry("2026-12-31T23:30:00Z", "x", "2027-01-01T00:15:00Z"),
                               entry("yesterday", "today", "now")}),
              45 * 60.0);
}

TEST(UtcTime, TimestampsReadBackToTheSecond) {
    EXPECT_EQ(parseUtc("1970-01-01T00:00:00Z"), 0);
    EXPECT_EQ(parseUtc("2026-12-14T05:10:45Z"), 1797225045);
    EXPECT_FALSE(parseUtc("2026-12-14 05:10:45"));
    EXPECT_FALSE(parseUtc("2026-12-14T05:10:45Z trailing"));
    EXPECT_FALSE(parseUtc(""));
    const auto now = parseUtc(utcNow());
    ASSERT_TRUE(now);
    EXPECT_NEAR(static_cast<double>(*now), static_cast<double>(std::time(nullptr)), 2.0);
}
