// The SQLite store: schema checks, round trips, the process lock, and read-only access.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <utility>
#include <vector>

#include "StoreTestFiles.hpp"
#include "engine/Error.hpp"
#include "store/ResultReader.hpp"
#include "store/ResultStore.hpp"
#include "store/TaskListing.hpp"
#include "store/TaskQueries.hpp"
#include "store/Transaction.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

namespace {

using test::readBytes;
using test::schemaText;

TaskSpec spec(const std::string& key, double nu, double gamma) {
    return test::taskSpec(key, nu, gamma);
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

// The schema of version 1 exactly as jamsweep 1 created it (store/ResultStore.cpp before schema
// version 2), so that the migration is tested on a real v1 file, not on what the code now says
// v1 was.
constexpr const char* kSchemaV1 =
    R"sql(CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE campaigns (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL UNIQUE,
    file_path TEXT NOT NULL,
    file_text TEXT NOT NULL,
    file_hash TEXT NOT NULL,
    created_at TEXT NOT NULL,
    updated_at TEXT NOT NULL
);
CREATE TABLE tasks (
    id INTEGER PRIMARY KEY,
    key TEXT NOT NULL UNIQUE,
    hash TEXT NOT NULL UNIQUE,
    law TEXT NOT NULL,
    n INTEGER NOT NULL,
    eta REAL NOT NULL,
    dt REAL NOT NULL,
    skin REAL NOT NULL,
    equilibrate_strain REAL NOT NULL,
    production_strain REAL NOT NULL,
    nu REAL NOT NULL,
    gamma REAL NOT NULL,
    seed INTEGER NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('pending', 'running', 'done', 'failed')),
    attempts INTEGER NOT NULL DEFAULT 0,
    error TEXT,
    cost REAL NOT NULL,
    run_file TEXT NOT NULL,
    created_at TEXT NOT NULL,
    started_at TEXT,
    finished_at TEXT,
    wall_s REAL,
    host TEXT,
    code_version TEXT
);
CREATE INDEX tasks_status ON tasks(status);
CREATE TABLE campaign_tasks (
    campaign_id INTEGER NOT NULL REFERENCES campaigns(id),
    task_id INTEGER NOT NULL REFERENCES tasks(id),
    PRIMARY KEY (campaign_id, task_id)
) WITHOUT ROWID;
CREATE TABLE task_errors (
    task_id INTEGER NOT NULL REFERENCES tasks(id),
    attempt INTEGER NOT NULL,
    error TEXT NOT NULL,
    at TEXT NOT NULL
);
CREATE TABLE task_results (
    task_id INTEGER PRIMARY KEY REFERENCES tasks(id),
    sigma REAL NOT NULL,
    sigma_err REAL,
    sigma_neff REAL,
    pi REAL NOT NULL,
    pi_err REAL,
    pi_neff REAL,
    pressure REAL NOT NULL,
    pressure_err REAL,
    pressure_neff REAL,
    n1 REAL NOT NULL,
    n1_err REAL,
    n1_neff REAL,
    n2 REAL NOT NULL,
    n2_err REAL,
    n2_neff REAL,
    temperature REAL NOT NULL,
    temperature_err REAL,
    temperature_neff REAL,
    coordination REAL NOT NULL,
    coordination_err REAL,
    coordination_neff REAL,
    dissipation REAL NOT NULL,
    dissipation_err REAL,
    dissipation_neff REAL,
    elastic_energy REAL NOT NULL,
    elastic_energy_err REAL,
    elastic_energy_neff REAL,
    strain REAL NOT NULL,
    steps INTEGER NOT NULL,
    samples INTEGER NOT NULL,
    errors_converged INTEGER NOT NULL,
    inertial_number REAL,
    inertial_number_err REAL,
    friction REAL,
    friction_err REAL,
    particle_steps_per_s REAL,
    recorded_at TEXT NOT NULL
);
CREATE VIEW results AS
SELECT c.name AS campaign, t.law, t.n, t.eta, t.dt, t.nu, t.gamma, t.seed,
       r.sigma, r.sigma_err, r.pi, r.pi_err, r.temperature, r.temperature_err,
       r.coordination, r.coordination_err, r.strain,
       r.pressure, r.pressure_err, r.n1, r.n1_err, r.n2, r.n2_err,
       r.dissipation, r.dissipation_err, r.elastic_energy, r.elastic_energy_err,
       r.sigma_neff, r.pi_neff, r.errors_converged,
       r.inertial_number, r.inertial_number_err, r.friction, r.friction_err,
       t.equilibrate_strain, t.production_strain, t.key AS task_key, t.hash AS task_hash
FROM task_results r JOIN tasks t ON t.id = r.task_id
JOIN campaign_tasks ct ON ct.task_id = t.id JOIN campaigns c ON c.id = ct.campaign_id;)sql";

// A v1 database with one campaign and one finished constant-volume task.
void writeV1Database(const fs::path& db) {
    sql::Database d(db, sql::Database::Mode::ReadWriteCreate);
    d.exec(kSchemaV1);
    d.exec("PRAGMA application_id = 1246581591; PRAGMA user_version = 1;"
           "INSERT INTO meta VALUES ('schema_version', '1'), ('created_at', 'then');"
           "INSERT INTO campaigns VALUES (1, 'old', 'old.toml', 'text', 'hash', 'then', 'then');"
           "INSERT INTO tasks(id, key, hash, law, n, eta, dt, skin, equilibrate_strain, "
           "production_strain, nu, gamma, seed, status, cost, run_file, created_at) VALUES "
           "(1, 'k-old', 'h-old', 'linear', 1728, 1, 0.05, 0.2, 2, 5, 0.64, 0.001, 1, 'done', 1e9, "
           "'h-old.h5', 'then');"
           "INSERT INTO campaign_tasks VALUES (1, 1);");
    std::string cols = "task_id", values = "1";
    for (auto name : kObservableNames) {
        cols += ", " + std::string(name) + ", " + std::string(name) + "_err";
        values += ", 0.5, 0.01";
    }
    d.exec("INSERT INTO task_results(" + cols +
           ", strain, steps, samples, errors_converged, recorded_at) VALUES (" + values +
           ", 5, 100, 1000, 1, 'then')");
}

std::vector<std::string> columnsOf(sql::Database& d, const std::string& table) {
    auto st = d.prepare("SELECT * FROM " + table + " LIMIT 0");
    std::vector<std::string> names;
    for (int i = 0; i < st.columnCount(); ++i)
        names.push_back(st.columnName(i));
    return names;
}

} // namespace

TEST(ResultStore, RoundTripsTasksAndResultsThroughTheResultsView) {
    const fs::path dir = test::freshStoreDir("roundtrip");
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

TEST(ResultStore, TheSigmaPiCorrelationIsStoredAndNarrowsTheFrictionError) {
    const fs::path dir = test::freshStoreDir("correlation");
    const fs::path db = dir / "c.sqlite";
    {
        ResultStore store = ResultStore::openForWriting(db);
        const auto c = store.upsertCampaign("one", "one.toml", "text", "hash");
        const auto known = store.addTask(c, spec("k1", 0.63, 1e-2));
        const auto unknown = store.addTask(c, spec("k2", 0.64, 1e-2));
        SimulationResult r = fakeResult(0.003, 0.0125); // relative errors 0.01 and 0.02
        r.sigma_pi_correlation = 0.8;
        store.markRunning(known, "host", "v1");
        store.markDone(known, r, 1.0);
        store.markRunning(unknown, "host", "v1");
        store.markDone(unknown, fakeResult(0.003, 0.0125), 1.0); // correlation NaN
    }
    ResultStore ro = ResultStore::openForReading(db);
    auto st = ro.database().prepare(
        "SELECT sigma_pi_corr, friction_err, sigma_pi_corr IS NULL FROM results ORDER BY nu");
    ASSERT_TRUE(st.step());
    EXPECT_EQ(st.getDouble(0), 0.8);
    // (d mu / mu)^2 = e_s^2 + e_p^2 - 2 rho e_s e_p
    EXPECT_NEAR(st.getDouble(1), 0.24 * std::sqrt(1e-4 + 4e-4 - 2 * 0.8 * 0.01 * 0.02), 1e-15);
    ASSERT_TRUE(st.step());
    EXPECT_EQ(st.getInt(2), 1) << "unknown is NULL, not 0";
    EXPECT_NEAR(st.getDouble(1), 0.24 * std::hypot(0.01, 0.02), 1e-15) << "independent";
    const auto records = readResults(ro);
    ASSERT_EQ(records.size(), 2u);
    EXPECT_EQ(records[0].sigma_pi_corr, 0.8);
    EXPECT_TRUE(std::isnan(records[1].sigma_pi_corr));
}

TEST(ResultStore, InterruptedTasksReturnToPending) {
    const fs::path db = test::freshStoreDir("interrupt") / "c.sqlite";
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

// CPU time adds up over a task's segments like wall time; one segment without it (not measured,
// or run before schema 5) makes the task's CPU time unknown, unless the run's own CPU time, carried
// over its checkpoints, comes with a later segment. The ETA's rate reads the
// most recent finished tasks with a CPU time, a given number per law.
TEST(ResultStore, CpuTimeAddsUpOverSegmentsAndIsUnknownOnceASegmentLacksIt) {
    const fs::path db = test::freshStoreDir("cpu") / "c.sqlite";
    ResultStore store = ResultStore::openForWriting(db);
    const auto c = store.upsertCampaign("one", "one.toml", "text", "hash");
    const auto t = store.addTask(c, spec("k1", 0.63, 1e-2));
    const auto u = store.addTask(c, spec("k2", 0.64, 1e-2));
    const auto w = store.addTask(c, spec("k3", 0.65, 1e-2));
    auto cpu = [&](std::int64_t id) {
        auto st = store.database().prepare("SELECT cpu_s FROM tasks WHERE id = ?");
        st.bind(1, id);
        EXPECT_TRUE(st.step());
        return st.isNull(0) ? std::optional<double>() : std::optional<double>(st.getDouble(0));
    };
    store.markRunning(t, "host", "v1");
    store.markInterrupted(t, 2.5, 2.0);
    store.markRunning(t, "host", "v1");
    store.markDone(t, fakeResult(0.003, 0.0125), 1.5, 1.25);
    EXPECT_EQ(cpu(t), std::optional<double>(3.25));
    store.markRunning(u, "host", "v1");
    store.markInterrupted(u, 2.5); // not measured
    store.markRunning(u, "host", "v1");
    store.markDone(u, fakeResult(0.003, 0.0125), 1.5, 1.25);
    EXPECT_EQ(cpu(u), std::nullopt);
    EXPECT_DOUBLE_EQ(*store.campaignTasks(c)[1].wall_s, 4.0);
    // A process killed in its first segment (reset by the next writer) leaves it unknown too.
    const auto k = store.addTask(c, spec("k4", 0.66, 1e-2));
    store.markRunning(k, "host", "v1");
    EXPECT_EQ(store.resetInterrupted(), 1);
    store.markRunning(k, "host", "v1");
    store.markDone(k, fakeResult(0.003, 0.0125), 1.5, 1.25);
    EXPECT_EQ(cpu(k), std::nullopt);
    // The run's CPU time carried over its checkpoints replaces the unknown total, and the sum.
    const auto r = store.addTask(c, spec("k5", 0.67, 1e-2));
    store.markRunning(r, "host", "v1");
    EXPECT_EQ(store.resetInterrupted(), 1);
    store.markRunning(r, "host", "v1");
    store.markInterrupted(r, 3.0, 2.0, 6.5);
    EXPECT_EQ(cpu(r), std::optional<double>(6.5));
    store.markRunning(r, "host", "v1");
    store.markDone(r, fakeResult(0.003, 0.0125), 1.5, 1.25, 9.0); // replaced, not added to
    EXPECT_EQ(cpu(r), std::optional<double>(9.0));
    store.database().exec("UPDATE tasks SET status = 'pending' WHERE id IN (" + std::to_string(k) +
                          ", " + std::to_string(r) + ")");
    store.markRunning(w, "host", "v1");
    store.markFailed(w, "blew up", 1.0, 0.5);
    EXPECT_EQ(cpu(w), std::optional<double>(0.5));

    // The rates' tasks: done with a CPU time, newest first, at most per_law of each law.
    store.database().exec("UPDATE tasks SET status = 'done', cpu_s = 1.0, finished_at = "
                          "'2999-01-01T00:00:00Z' WHERE id = " +
                          std::to_string(w));
    const auto two = store.recentFinishedTaskTimes(2);
    ASSERT_EQ(two.size(), 2u);
    EXPECT_EQ(two[0].cpu_s, 1.0); // w, finished last
    EXPECT_EQ(two[1].cpu_s, 3.25);
    EXPECT_EQ(two[1].law, "linear");
    EXPECT_DOUBLE_EQ(two[1].cost, store.campaignTasks(c)[0].spec.cost);
    ASSERT_EQ(store.recentFinishedTaskTimes(1).size(), 1u);
    EXPECT_EQ(store.recentFinishedTaskTimes(1)[0].cpu_s, 1.0);
}

TEST(ResultStore, ASecondWriterIsRefusedWithAClearMessage) {
    const fs::path db = test::freshStoreDir("lock") / "c.sqlite";
    ResultStore first = ResultStore::openForWriting(db);
    try {
        ResultStore second = ResultStore::openForWriting(db);
        FAIL() << "a second writer must be refused";
    } catch (const Error& e) {
        // The holder by pid and host: on a cluster it may be another node's process.
        char host[256] = {};
        ASSERT_EQ(::gethostname(host, sizeof host - 1), 0);
        EXPECT_NE(std::string(e.what()).find("another jamsweep process (pid " +
                                             std::to_string(::getpid()) + " on " + host + ")"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_NO_THROW(ResultStore::openForReading(db)) << "readers are welcome";
}

// Refused, read or written, with the file left as it was and nothing beside it: SQLite's read-only
// connection to a WAL file made a -wal and -shm and left them there (the file's header settles
// these before SQLite opens it).
TEST(ResultStore, AFileNotOfOursOrOfAFutureSchemaIsRefusedAndLeftUntouched) {
    const fs::path dir = test::freshStoreDir("schema");
    const fs::path foreign = dir / "foreign.sqlite", future = dir / "future.sqlite",
                   tagged = dir / "tagged.sqlite";
    {
        sql::Database d(foreign, sql::Database::Mode::ReadWriteCreate);
        d.exec("CREATE TABLE x(a); INSERT INTO x VALUES (1);");
    }
    {
        sql::Database d(tagged, sql::Database::Mode::ReadWriteCreate);
        d.exec("PRAGMA journal_mode = WAL; PRAGMA application_id = 42; CREATE TABLE x(a);");
    }
    { ResultStore s = ResultStore::openForWriting(future); } // a WAL database
    {
        sql::Database d(future, sql::Database::Mode::ReadWrite);
        d.exec("PRAGMA user_version = 99");
    }
    // Not SQLite: short (SQLite judges it), and a header's length of text (the header does).
    const fs::path notes = dir / "notes.sqlite", long_notes = dir / "long-notes.sqlite";
    std::ofstream(notes) << "these are my notes, not a database\n";
    std::ofstream(long_notes) << std::string(200, 'n');
    auto entries = [&dir] { return test::directoryNames(dir); };
    const std::vector<std::string> listed = entries();
    for (const std::string& name : listed)
        ASSERT_FALSE(name.ends_with("-wal") || name.ends_with("-shm")) << name;
    const std::pair<fs::path, std::string> cases[] = {
        {notes, "notes.sqlite: not a jamsweep database"},
        {long_notes, "long-notes.sqlite: not a jamsweep database (not an SQLite file)"},
        {foreign, "not a jamsweep database (SQLite application_id 0)"},
        {tagged, "not a jamsweep database (SQLite application_id 42)"},
        {future, "schema version 99 is not supported (this jamsweep reads versions 1 to " +
                     std::to_string(kSchemaVersion) + ")"}};
    for (const auto& [p, words] : cases) {
        const std::string before = readBytes(p);
        for (int mode = 0; mode < 2; ++mode) {
            try {
                if (mode == 0)
                    ResultStore::openForWriting(p);
                else
                    ResultStore::openForReading(p);
                ADD_FAILURE() << p << " opened";
            } catch (const Error& e) {
                EXPECT_EQ(e.code(), ErrorCode::Storage);
                EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
            }
            EXPECT_EQ(readBytes(p), before) << p;
            EXPECT_EQ(entries(), listed) << p << (mode == 0 ? " written" : " read");
        }
    }
}

TEST(ResultStore, ReadOnlyAccessRefusesWrites) {
    const fs::path db = test::freshStoreDir("ro") / "c.sqlite";
    {
        ResultStore s = ResultStore::openForWriting(db);
        s.upsertCampaign("one", "f", "t", "h");
    }
    ResultStore ro = ResultStore::openForReading(db);
    EXPECT_THROW(ro.database().exec("DELETE FROM campaigns"), Error);
    EXPECT_EQ(ro.database().queryInt("SELECT count(*) FROM campaigns"), 1);
}

TEST(Transaction, RollsBackUnlessCommitted) {
    const fs::path db = test::freshStoreDir("tx") / "t.sqlite";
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

TEST(ResultStore, MigratesAVersion1DatabaseInPlaceWhenOpenedForWriting) {
    const fs::path dir = test::freshStoreDir("migrate");
    const fs::path old_db = dir / "old.sqlite", new_db = dir / "new.sqlite";
    writeV1Database(old_db);
    std::vector<std::string> v1_columns;
    {
        sql::Database d(old_db, sql::Database::Mode::ReadOnly);
        v1_columns = columnsOf(d, "results");
    }
    {
        ResultStore store = ResultStore::openForWriting(old_db);
        // through 2 (constant pressure), 3 (processes), 4 (their machine) and 5 (CPU times) to 6
        // (the Sigma-Pi correlation)
        EXPECT_EQ(store.schemaVersion(), kSchemaVersion);
        sql::Database& d = store.database();
        EXPECT_EQ(d.queryInt("PRAGMA user_version"), kSchemaVersion);
        EXPECT_EQ(d.queryInt("SELECT value FROM meta WHERE key = 'schema_version'"),
                  kSchemaVersion);
        EXPECT_EQ(d.queryInt("SELECT count(*) FROM processes"), 0);
        // every v1 column in its place, the new ones appended
        std::vector<std::string> expected = v1_columns;
        expected.insert(expected.end(), {"ensemble", "pi_target", "nu_err", "sigma_pi_corr"});
        EXPECT_EQ(columnsOf(d, "results"), expected);
        // the old task is a constant-volume one, its result intact, its correlation unknown
        auto st = d.prepare("SELECT nu, sigma, ensemble, pi_target IS NULL, nu_err IS NULL, "
                            "task_key, sigma_pi_corr IS NULL FROM results");
        ASSERT_TRUE(st.step());
        EXPECT_EQ(st.getDouble(0), 0.64);
        EXPECT_EQ(st.getDouble(1), 0.5);
        EXPECT_EQ(st.getText(2), "constant-volume");
        EXPECT_EQ(st.getInt(3), 1);
        EXPECT_EQ(st.getInt(4), 1);
        EXPECT_EQ(st.getText(5), "k-old");
        EXPECT_EQ(st.getInt(6), 1);
        EXPECT_FALSE(st.step());
        const auto tasks = store.campaignTasks(1);
        ASSERT_EQ(tasks.size(), 1u);
        EXPECT_EQ(tasks[0].spec.config.ensemble, Ensemble::ConstantVolume);

        // a constant-pressure task next to it: nu in the view is the measured one
        TaskSpec cp = spec("k-cp", 0.62, 1e-2);
        cp.config.ensemble = Ensemble::ConstantPressure;
        cp.config.pi_target = 0.02;
        cp.config.barostat_strain = 0.5;
        const auto id = store.addTask(1, cp);
        SimulationResult r = fakeResult(0.004, 0.02);
        r.nu = Estimate{0.652, 0.0003, 80, 1000, true};
        store.markRunning(id, "host", "v2");
        store.markDone(id, r, 1.0);
        auto q = d.prepare("SELECT nu, nu_err, pi_target, ensemble FROM results WHERE task_key = "
                           "'k-cp'");
        ASSERT_TRUE(q.step());
        EXPECT_EQ(q.getDouble(0), 0.652);
        EXPECT_EQ(q.getDouble(1), 0.0003);
        EXPECT_EQ(q.getDouble(2), 0.02);
        EXPECT_EQ(q.getText(3), "constant-pressure");
        EXPECT_EQ(d.queryInt("SELECT count(*) FROM tasks WHERE key = 'k-cp' AND nu = 0.62"), 1)
            << "tasks.nu keeps the preparation's volume fraction";
        const auto back = store.campaignTasks(1);
        ASSERT_EQ(back.size(), 2u);
        EXPECT_EQ(back[1].spec.config.ensemble, Ensemble::ConstantPressure);
        EXPECT_EQ(back[1].spec.config.pi_target, 0.02);
        EXPECT_EQ(back[1].spec.config.barostat_strain, 0.5);
    }
    // a new database and a migrated one have the same schema
    { ResultStore fresh = ResultStore::openForWriting(new_db); }
    sql::Database a(old_db, sql::Database::Mode::ReadOnly),
        b(new_db, sql::Database::Mode::ReadOnly);
    EXPECT_EQ(schemaText(a), schemaText(b));
}

TEST(ResultStore, ReadsAVersion1DatabaseWithoutChangingIt) {
    const fs::path db = test::freshStoreDir("readv1") / "old.sqlite";
    writeV1Database(db);
    {
        // A failed task beside the finished one, for status's questions below.
        sql::Database d(db, sql::Database::Mode::ReadWrite);
        d.exec("INSERT INTO tasks(id, key, hash, law, n, eta, dt, skin, equilibrate_strain, "
               "production_strain, nu, gamma, seed, status, attempts, error, cost, run_file, "
               "created_at) VALUES (2, 'k-bad', 'h-bad', 'linear', 1728, 1, 0.05, 0.2, 2, 5, "
               "0.66, 0.01, 3, 'failed', 1, 'blew up', 1e9, 'h-bad.h5', 'then');"
               "INSERT INTO campaign_tasks VALUES (1, 2);");
    }
    const std::string before = readBytes(db);
    {
        ResultStore store = ResultStore::openForReading(db);
        EXPECT_EQ(store.schemaVersion(), 1);
        auto st = store.database().prepare(
            "SELECT nu, ensemble, pi_target IS NULL, nu_err IS NULL FROM results");
        ASSERT_TRUE(st.step());
        EXPECT_EQ(st.getDouble(0), 0.64);
        EXPECT_EQ(st.getText(1), "constant-volume");
        EXPECT_EQ(st.getInt(2), 1);
        EXPECT_EQ(st.getInt(3), 1);
        EXPECT_EQ(store.status().size(), 1u);
        // status's questions: a v1 table has no ensemble, so every point is a volume fraction.
        const auto t = taskOfRunFile(store, "h-old.h5", "Pi*");
        ASSERT_TRUE(t.has_value());
        EXPECT_EQ(t->point.label, "nu");
        EXPECT_DOUBLE_EQ(t->point.value, 0.64);
        const auto failed = failedTasks(store, 10, "Pi");
        ASSERT_EQ(failed.size(), 1u);
        EXPECT_EQ(failed[0].point.label, "nu");
        EXPECT_DOUBLE_EQ(failed[0].point.value, 0.66);
        EXPECT_EQ(failed[0].point.seed, 3);
        EXPECT_EQ(failed[0].error, "blew up");
        EXPECT_EQ(doneTaskCount(store), 1);
    }
    EXPECT_EQ(readBytes(db), before);
    sql::Database d(db, sql::Database::Mode::ReadOnly);
    EXPECT_EQ(d.queryInt("PRAGMA user_version"), 1);
}

TEST(TaskListing, ReadsAVersion1DatabaseAndCountsATaskInTwoDatabasesOnce) {
    const fs::path dir = test::freshStoreDir("listing");
    writeV1Database(dir / "v1.sqlite");
    const std::string v1_before = readBytes(dir / "v1.sqlite");
    const std::vector<ListedTask> v1 = listTasks({dir / "v1.sqlite"});
    ASSERT_EQ(v1.size(), 1u);
    EXPECT_EQ(v1[0].hash, "h-old");
    EXPECT_EQ(v1[0].law, "linear");
    EXPECT_FALSE(v1[0].constant_pressure);
    EXPECT_DOUBLE_EQ(v1[0].nu, 0.64);
    EXPECT_EQ(v1[0].seed, 1);
    EXPECT_EQ(v1[0].status, TaskStatus::Done);
    EXPECT_EQ(readBytes(dir / "v1.sqlite"), v1_before); // read-only: not migrated

    // Two pending tasks in a; b is a copy of a in which the first is done.
    std::int64_t first = 0;
    {
        ResultStore a = ResultStore::openForWriting(dir / "a.sqlite");
        const std::int64_t c = a.upsertCampaign("c", "c.toml", "text", "hash");
        first = a.addTask(c, spec("one", 0.63, 1e-3));
        a.addTask(c, spec("two", 0.64, 1e-3));
    }
    fs::copy_file(dir / "a.sqlite", dir / "b.sqlite");
    {
        ResultStore b = ResultStore::openForWriting(dir / "b.sqlite");
        b.markRunning(first, "test", "test");
        b.markDone(first, fakeResult(0.003, 0.0125), 1.0);
    }
    const std::vector<ListedTask> both = listTasks({dir / "a.sqlite", dir / "b.sqlite"});
    ASSERT_EQ(both.size(), 2u);
    EXPECT_EQ(both[0].hash, "hone");
    EXPECT_EQ(both[0].status, TaskStatus::Done); // done in b outranks pending in a
    EXPECT_EQ(both[1].status, TaskStatus::Pending);
    EXPECT_EQ(listTasks({dir / "a.sqlite", dir / "a.sqlite"}).size(), 2u);
    EXPECT_EQ(listTasks({dir / "a.sqlite"})[0].status, TaskStatus::Pending);
    EXPECT_TRUE(listTasks({dir / "a.sqlite"})[1].in_campaign);

    // The second task dropped from a's campaign (as an edited file does): outside every campaign
    // in a, in one in b.
    {
        ResultStore a = ResultStore::openForWriting(dir / "a.sqlite");
        a.database().exec("DELETE FROM campaign_tasks WHERE task_id != " + std::to_string(first));
    }
    EXPECT_FALSE(listTasks({dir / "a.sqlite"})[1].in_campaign);
    EXPECT_TRUE(listTasks({dir / "a.sqlite"})[0].in_campaign);
    EXPECT_TRUE(listTasks({dir / "a.sqlite", dir / "b.sqlite"})[1].in_campaign);
    // A stale 'running' copy outside every campaign does not hide b's pending one in a campaign.
    {
        ResultStore a = ResultStore::openForWriting(dir / "a.sqlite");
        a.database().exec("UPDATE tasks SET status = 'running' WHERE id != " +
                          std::to_string(first));
    }
    const std::vector<ListedTask> stale = listTasks({dir / "a.sqlite", dir / "b.sqlite"});
    EXPECT_EQ(stale[1].status, TaskStatus::Running);
    EXPECT_TRUE(stale[1].in_campaign);
}

namespace {

// Runs `body` in a child process that cannot write `dir` (as nobody when this runs as root, whom
// chmod does not stop) and returns its exit code; what it writes to `message` comes back.
int inChildThatCannotWrite(const fs::path& dir, const std::function<int(std::string&)>& body,
                           std::string& message) {
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                             fs::perms::group_exec | fs::perms::others_read |
                             fs::perms::others_exec);
    int fds[2];
    if (pipe(fds) != 0) return -1;
    const pid_t child = fork();
    if (child == 0) {
        close(fds[0]);
        if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(90);
        if (access(dir.c_str(), W_OK) == 0) _exit(91); // the test could not take the right away
        std::string out;
        const int code = body(out);
        if (!out.empty() && write(fds[1], out.data(), out.size()) < 0) _exit(92);
        _exit(code);
    }
    close(fds[1]);
    char buf[512];
    for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;)
        message.append(buf, static_cast<std::size_t>(n));
    close(fds[0]);
    int status = 0;
    waitpid(child, &status, 0);
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

TEST(ResultStore, ReadsADatabaseInADirectoryItCannotWrite) {
    // A WAL database needs a -shm file to be read, which SQLite cannot make in a read-only
    // directory: the reader must fall back to the file alone, and refuse, saying why, when a
    // -wal file beside it may hold what the file lacks.
    const fs::path dir = test::freshStoreDir("readonly-dir");
    const fs::path db = dir / "c.sqlite";
    {
        ResultStore store = ResultStore::openForWriting(db);
        const auto c = store.upsertCampaign("one", "one.toml", "text", "hash");
        const auto t = store.addTask(c, spec("k1", 0.63, 1e-2));
        store.addTask(c, spec("k2", 0.64, 1e-2));
        store.markRunning(t, "host", "v1");
        store.markDone(t, fakeResult(0.003, 0.0125), 1.5);
    }
    fs::remove(dir / "c.sqlite.lock");
    ASSERT_FALSE(fs::exists(dir / "c.sqlite-shm"));
    ASSERT_FALSE(fs::exists(dir / "c.sqlite-wal"));
    const std::string before = readBytes(db);
    fs::permissions(db, fs::perms::others_read | fs::perms::group_read, fs::perm_options::add);
    std::string message;
    const int code = inChildThatCannotWrite(
        dir,
        [&](std::string& out) {
            try {
                ResultStore store = ResultStore::openForReading(db);
                const auto records = readResults({db}, "");
                out = std::to_string(store.campaignTasks(1).size()) + " tasks, " +
                      std::to_string(records.size()) + " results";
                return records.size() == 1 && records[0].sigma.value == 0.003 ? 0 : 1;
            } catch (const Error& e) {
                out = e.what();
                return 2;
            }
        },
        message);
    EXPECT_EQ(code, 0) << message;
    EXPECT_EQ(message, "2 tasks, 1 results");
    EXPECT_FALSE(fs::exists(dir / "c.sqlite-shm"));
    EXPECT_EQ(readBytes(db), before);

    // A -wal left beside it (a writer killed elsewhere): reading the file alone could miss
    // results, so it is refused with a message that names the file and the way out.
    {
        std::ofstream wal(dir / "c.sqlite-wal");
        wal << "not empty";
    }
    fs::permissions(dir / "c.sqlite-wal", fs::perms::others_read, fs::perm_options::add);
    message.clear();
    const int refused = inChildThatCannotWrite(
        dir,
        [&](std::string& out) {
            try {
                ResultStore::openForReading(db);
                return 1;
            } catch (const Error& e) {
                out = e.what();
                return e.code() == ErrorCode::Storage ? 0 : 3;
            }
        },
        message);
    EXPECT_EQ(refused, 0) << message;
    EXPECT_NE(message.find("c.sqlite-wal"), std::string::npos) << message;
    EXPECT_NE(message.find("copy both to a writable directory"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(readBytes(db), before);

    // Through a link in another read-only directory: SQLite keeps the -wal beside the file the
    // link points to, so that is where the check must look.
    const fs::path links = test::freshStoreDir("readonly-link");
    fs::create_symlink(db, links / "c.sqlite");
    fs::permissions(dir, fs::perms::owner_write, fs::perm_options::remove); // not as root either
    message.clear();
    const int linked = inChildThatCannotWrite(
        links,
        [&](std::string& out) {
            try {
                ResultStore::openForReading(links / "c.sqlite");
                return 1;
            } catch (const Error& e) {
                out = e.what();
                return 0;
            }
        },
        message);
    fs::permissions(dir, fs::perms::owner_write, fs::perm_options::add);
    EXPECT_EQ(linked, 0) << message;
    EXPECT_NE(message.find((dir / "c.sqlite-wal").string()), std::string::npos) << message;
}

// A new database named through a link whose target does not exist yet: SQLite creates it beside
// the target, and its lock is the target's, as it is for every later run through either name (the
// link's own lock let a second writer in by the other name).
TEST(ResultStore, ADatabaseCreatedThroughADanglingLinkIsLockedAsItsTarget) {
    const fs::path links = test::freshStoreDir("dangling-link");
    const fs::path target_dir = test::freshStoreDir("dangling-target");
    fs::create_symlink(target_dir / "c.sqlite", links / "c.sqlite");
    ASSERT_FALSE(fs::exists(links / "c.sqlite")) << "dangling";
    {
        ResultStore s = ResultStore::openForWriting(links / "c.sqlite");
        EXPECT_TRUE(fs::is_regular_file(target_dir / "c.sqlite"));
        EXPECT_FALSE(fs::exists(links / "c.sqlite.lock"));
        try {
            ResultStore::lockForWriting(target_dir / "c.sqlite");
            ADD_FAILURE() << "a second writer by the target's name took a lock of its own";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("another jamsweep process"), std::string::npos)
                << e.what();
        }
    }
    fs::remove_all(links);
    fs::remove_all(target_dir);
}
