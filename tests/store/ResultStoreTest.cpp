// The SQLite store: schema checks, round trips, the process lock, and read-only access.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/Error.hpp"
#include "store/ResultStore.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
    const fs::path dir =
        fs::temp_directory_path() / ("jamsweep-store-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

TaskSpec spec(const std::string& key, double nu, double gamma) {
    TaskSpec s;
    s.key = key;
    s.hash = "h" + key;
    s.config.nu = nu;
    s.config.shear_rate = gamma;
    s.config.dt = 0.05;
    s.cost = 1e6;
    s.run_file = s.hash + ".h5";
    return s;
}

SimulationResult fakeResult(double sigma, double pi) {
    SimulationResult r;
    for (auto& e : r.estimates)
        e.mean = 1.0, e.error = 0.1, e.effective_samples = 50, e.converged = true, e.samples = 1000;
    r.estimates[kSigma].mean = sigma;
    r.estimates[kSigma].error = sigma * 0.01;
    r.estimates[kPi].mean = pi;
    r.estimates[kPi].error = pi * 0.02;
    r.strain = 5.0;
    r.steps = 123;
    return r;
}

} // namespace

TEST(ResultStore, RoundTripsTasksAndResultsThroughTheResultsView) {
    const fs::path dir = freshDir("roundtrip");
    const fs::path db = dir / "c.sqlite";
    {
        ResultStore store = ResultStore::openForWriting(db);
        const auto c1 = store.upsertCampaign("one", "one.toml", "text", "hash");
        const auto c2 = store.upsertCampaign("two", "two.toml", "text2", "hash2");
        const auto t1 = store.addTask(c1, spec("k1", 0.63, 1e-2));
        const auto t2 = store.addTask(c1, spec("k2", 0.64, 1e-2));
        EXPECT_EQ(store.addTask(c2, spec("k1", 0.63, 1e-2)), t1) << "same key, same task";
        store.markRunning(t1, "host", "v1");
        store.markDone(t1, fakeResult(0.003, 0.0125), 1.5);
        store.markRunning(t2, "host", "v1");
        store.markFailed(t2, "the run blew up");
        const auto tasks = store.campaignTasks(c1);
        ASSERT_EQ(tasks.size(), 2u);
        EXPECT_EQ(tasks[0].status, TaskStatus::Done);
        EXPECT_EQ(tasks[1].status, TaskStatus::Failed);
        EXPECT_EQ(tasks[1].error, "the run blew up");
        EXPECT_DOUBLE_EQ(tasks[0].spec.config.nu, 0.63);
        EXPECT_EQ(store.retryFailed(c1, 1), 0) << "one failure uses the single attempt";
        EXPECT_EQ(store.retryFailed(c1, 2), 1);
    }
    ResultStore ro = ResultStore::openForReading(db);
    auto st = ro.database().prepare("SELECT campaign, sigma, sigma_err, pi, inertial_number, "
                                    "friction, friction_err FROM results ORDER BY campaign");
    ASSERT_TRUE(st.step());
    EXPECT_EQ(st.getText(0), "one");
    EXPECT_EQ(st.getDouble(1), 0.003); // exact: REAL round trips doubles
    EXPECT_EQ(st.getDouble(2), 0.003 * 0.01);
    EXPECT_EQ(st.getDouble(3), 0.0125);
    EXPECT_DOUBLE_EQ(st.getDouble(4), 1e-2 / std::sqrt(0.0125));
    EXPECT_DOUBLE_EQ(st.getDouble(5), 0.003 / 0.0125);
    EXPECT_NEAR(st.getDouble(6), 0.24 * std::hypot(0.01, 0.02), 1e-15);
    ASSERT_TRUE(st.step());
    EXPECT_EQ(st.getText(0), "two") << "a shared task appears under both campaigns";
    EXPECT_FALSE(st.step());
    const auto status = ro.status();
    ASSERT_EQ(status.size(), 2u);
    EXPECT_EQ(status[0].done, 1);
    EXPECT_EQ(status[0].pending, 1); // retried
    EXPECT_EQ(ro.database().queryInt("SELECT count(*) FROM task_errors"), 1);
    auto check = ro.database().prepare("PRAGMA integrity_check");
    ASSERT_TRUE(check.step());
    EXPECT_EQ(check.getText(0), "ok");
}

TEST(ResultStore, InterruptedTasksReturnToPending) {
    const fs::path db = freshDir("interrupt") / "c.sqlite";
    ResultStore store = ResultStore::openForWriting(db);
    const auto c = store.upsertCampaign("one", "one.toml", "text", "hash");
    const auto t = store.addTask(c, spec("k1", 0.63, 1e-2));
    store.markRunning(t, "host", "v1");
    EXPECT_EQ(store.resetInterrupted(), 1);
    EXPECT_EQ(store.campaignTasks(c)[0].status, TaskStatus::Pending);
    // time adds up over the processes that worked on it
    store.markRunning(t, "host", "v1");
    store.markInterrupted(t, 2.5);
    store.markRunning(t, "host", "v1");
    store.markDone(t, fakeResult(0.003, 0.0125), 1.5);
    EXPECT_DOUBLE_EQ(*store.campaignTasks(c)[0].wall_s, 4.0);
}

TEST(ResultStore, ASecondWriterIsRefusedWithAClearMessage) {
    const fs::path db = freshDir("lock") / "c.sqlite";
    ResultStore first = ResultStore::openForWriting(db);
    try {
        ResultStore second = ResultStore::openForWriting(db);
        FAIL() << "a second writer must be refused";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("another jamsweep process"), std::string::npos)
            << e.what();
    }
    EXPECT_NO_THROW(ResultStore::openForReading(db)) << "readers are welcome";
}

TEST(ResultStore, ANonDatabaseFileIsRefusedAndLeftUntouched) {
    const fs::path dir = freshDir("garbage");
    const fs::path db = dir / "notes.sqlite";
    {
        std::ofstream out(db);
        out << "these are my notes, not a database\n";
    }
    const std::string before = readBytes(db);
    for (int mode = 0; mode < 2; ++mode) {
        try {
            if (mode == 0)
                ResultStore::openForWriting(db);
            else
                ResultStore::openForReading(db);
            FAIL();
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::Storage);
            EXPECT_NE(std::string(e.what()).find("not a jamsweep database"), std::string::npos)
                << e.what();
        }
    }
    EXPECT_EQ(readBytes(db), before);
}

TEST(ResultStore, AnotherApplicationsOrAFutureSchemaIsRefusedAndLeftUntouched) {
    const fs::path dir = freshDir("schema");
    const fs::path foreign = dir / "foreign.sqlite", future = dir / "future.sqlite";
    {
        sql::Database d(foreign, sql::Database::Mode::ReadWriteCreate);
        d.exec("CREATE TABLE x(a); INSERT INTO x VALUES (1);");
    }
    { ResultStore s = ResultStore::openForWriting(future); }
    {
        sql::Database d(future, sql::Database::Mode::ReadWrite);
        d.exec("PRAGMA user_version = 99");
    }
    for (const fs::path& p : {foreign, future}) {
        const std::string before = readBytes(p);
        try {
            ResultStore::openForWriting(p);
            FAIL() << p;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::Storage);
        }
        EXPECT_EQ(readBytes(p), before) << p;
    }
    try {
        ResultStore::openForWriting(future);
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("schema version 99"), std::string::npos) << e.what();
    }
}

TEST(ResultStore, ReadOnlyAccessRefusesWrites) {
    const fs::path db = freshDir("ro") / "c.sqlite";
    {
        ResultStore s = ResultStore::openForWriting(db);
        s.upsertCampaign("one", "f", "t", "h");
    }
    ResultStore ro = ResultStore::openForReading(db);
    EXPECT_THROW(ro.database().exec("DELETE FROM campaigns"), Error);
    EXPECT_EQ(ro.database().queryInt("SELECT count(*) FROM campaigns"), 1);
}

TEST(Transaction, RollsBackUnlessCommitted) {
    const fs::path db = freshDir("tx") / "t.sqlite";
    sql::Database d(db, sql::Database::Mode::ReadWriteCreate);
    d.exec("CREATE TABLE x(a)");
    {
        sql::Transaction tx(d);
        d.exec("INSERT INTO x VALUES (1)");
    }
    EXPECT_EQ(d.queryInt("SELECT count(*) FROM x"), 0);
    {
        sql::Transaction tx(d);
        d.exec("INSERT INTO x VALUES (1)");
        tx.commit();
    }
    EXPECT_EQ(d.queryInt("SELECT count(*) FROM x"), 1);
    try {
        d.exec("INSERT INTO nope VALUES (1)");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.detail(), SQLITE_ERROR) << "the SQLite code travels with the error";
    }
}
