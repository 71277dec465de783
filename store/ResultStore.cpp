#include "store/ResultStore.hpp"
#include "store/DatabaseHeader.hpp"
#include "store/RunsDirectory.hpp"
#include "store/Transaction.hpp"
#include "store/UtcTime.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <system_error>

#include "engine/Error.hpp"

namespace jamsweep {

namespace {

// The results table: for each observable its mean, standard error and effective samples.
std::string resultColumnsDdl() {
    std::string ddl;
    for (auto name : kObservableNames) {
        const std::string n(name);
        ddl += "    " + n + " REAL NOT NULL,\n    " + n + "_err REAL,\n    " + n + "_neff REAL,\n";
    }
    return ddl;
}

// The results view of a schema version. Version 2 appends three columns, so that every v1 column
// keeps its place, and takes nu from the results of a constant-pressure task (tasks.nu is the
// volume fraction it was prepared at).
std::string resultsViewSql(std::int64_t version) {
    const bool v2 = version >= 2, v6 = version >= 6;
    return std::string(
               "CREATE VIEW results AS\nSELECT c.name AS campaign, t.law, t.n, t.eta, t.dt, ") +
           (v2 ? "CASE WHEN t.ensemble = 'constant-pressure' THEN r.nu ELSE t.nu END AS nu"
               : "t.nu") +
           R"sql(, t.gamma, t.seed,
       r.sigma, r.sigma_err, r.pi, r.pi_err, r.temperature, r.temperature_err,
       r.coordination, r.coordination_err, r.strain,
       r.pressure, r.pressure_err, r.n1, r.n1_err, r.n2, r.n2_err,
       r.dissipation, r.dissipation_err, r.elastic_energy, r.elastic_energy_err,
       r.sigma_neff, r.pi_neff, r.errors_converged,
       r.inertial_number, r.inertial_number_err, r.friction, r.friction_err,
       t.equilibrate_strain, t.production_strain, t.key AS task_key, t.hash AS task_hash)sql" +
           (v2 ? ",\n       t.ensemble, t.pi_target, r.nu_err" : "") +
           (v6 ? ",\n       r.sigma_pi_corr" : "") + R"sql(
FROM task_results r JOIN tasks t ON t.id = r.task_id
JOIN campaign_tasks ct ON ct.task_id = t.id JOIN campaigns c ON c.id = ct.campaign_id;
)sql";
}

// Schema version 1, as every v1 database holds it. A new database is created as version 1 and
// migrated, so that new and migrated databases have exactly the same tables.
std::string schemaV1Sql() {
    return R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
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
)sql" + resultColumnsDdl() +
           R"sql(    strain REAL NOT NULL,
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
)sql" + resultsViewSql(1);
}

// Version 1 -> 2: constant-pressure tasks. The new columns go at the ends of their tables and of
// the results view; a v1 row is a constant-volume task.
std::string migrationV2Sql() {
    return R"sql(
ALTER TABLE tasks ADD COLUMN ensemble TEXT NOT NULL DEFAULT 'constant-volume'
    CHECK (ensemble IN ('constant-volume', 'constant-pressure'));
ALTER TABLE tasks ADD COLUMN pi_target REAL;
ALTER TABLE tasks ADD COLUMN barostat_strain REAL;
ALTER TABLE task_results ADD COLUMN nu REAL;
ALTER TABLE task_results ADD COLUMN nu_err REAL;
ALTER TABLE task_results ADD COLUMN nu_neff REAL;
DROP VIEW results;
)sql" + resultsViewSql(2) +
           R"sql(UPDATE meta SET value = '2' WHERE key = 'schema_version';
PRAGMA user_version = 2;
)sql";
}

// Version 2 -> 3: the processes that ran the database's campaigns (store/ProcessRecord.hpp).
constexpr const char* kMigrationV3Sql = R"sql(
CREATE TABLE processes (
    id INTEGER PRIMARY KEY,
    host TEXT NOT NULL,
    pid INTEGER NOT NULL,
    code_version TEXT NOT NULL,
    threads INTEGER NOT NULL,
    command TEXT NOT NULL,
    started_at TEXT NOT NULL,
    last_seen_at TEXT NOT NULL,
    ended_at TEXT,
    outcome TEXT CHECK (outcome IN ('finished', 'interrupted', 'failed'))
);
UPDATE meta SET value = '3' WHERE key = 'schema_version';
PRAGMA user_version = 3;
)sql";

// Version 3 -> 4: the machine each process ran on (host names alone, such as "vm", do not tell
// two machines apart); NULL for the rows of earlier processes.
constexpr const char* kMigrationV4Sql = R"sql(
ALTER TABLE processes ADD COLUMN machine TEXT;
UPDATE meta SET value = '4' WHERE key = 'schema_version';
PRAGMA user_version = 4;
)sql";

// Version 4 -> 5: the CPU time each task's threads got, summed over its segments like wall_s
// (the ETA's rate; wall time overstates a task's cost when tasks shared cores). NULL for the
// tasks of earlier versions, and for good for those that ran a segment before it.
constexpr const char* kMigrationV5Sql = R"sql(
ALTER TABLE tasks ADD COLUMN cpu_s REAL;
UPDATE meta SET value = '5' WHERE key = 'schema_version';
PRAGMA user_version = 5;
)sql";

// The error of mu = Sigma / Pi to first order, with the correlation rho of the errors of Sigma
// and Pi (independent when it is unknown, NaN, which makes the error a bound: rho > 0 in every
// run we measured):  (d mu / mu)^2 = e_s^2 + e_p^2 - 2 rho e_s e_p,  e = relative errors.
double frictionError(double sigma, double sigma_err, double pi, double pi_err, double rho) {
    const double r = std::isfinite(rho) ? rho : 0.0;
    const double es = sigma_err / sigma, ep = pi_err / pi;
    return std::abs(sigma / pi) * std::sqrt(std::max(0.0, es * es + ep * ep - 2.0 * r * es * ep));
}

// Version 5 -> 6: the correlation coefficient of the errors of Sigma and Pi of each run
// (engine/BlockingCovariance.hpp), appended to task_results and to the results view; NULL for the
// results of earlier versions and of runs continued from a checkpoint that lacked it.
std::string migrationV6Sql() {
    return R"sql(
ALTER TABLE task_results ADD COLUMN sigma_pi_corr REAL;
DROP VIEW results;
)sql" + resultsViewSql(6) +
           R"sql(UPDATE meta SET value = '6' WHERE key = 'schema_version';
PRAGMA user_version = 6;
)sql";
}

// The CPU time of the whole run carried over its checkpoints (parameter ?9) when the run file
// knew it: it replaces the sum, which a killed segment left unknown. Else adds a segment's CPU
// time (parameter ?2) to tasks.cpu_s, which stays NULL (unknown) once a segment was not measured:
// one before schema 5 left wall_s set and cpu_s NULL. Used in UPDATE tasks, where wall_s and
// cpu_s are the values before the update.
constexpr const char* kAddCpuSql = "cpu_s = CASE WHEN ?9 IS NOT NULL THEN ?9 "
                                   "WHEN ?2 IS NOT NULL AND (wall_s IS NULL OR cpu_s IS NOT NULL) "
                                   "THEN coalesce(cpu_s, 0) + ?2 END";

// A v1 database opened read-only is not migrated: this connection-private view puts the v2
// columns of the results view over it, with every task constant-volume.
constexpr const char* kReadV1Sql = R"sql(
CREATE TEMP VIEW results AS
SELECT *, 'constant-volume' AS ensemble, NULL AS pi_target, NULL AS nu_err FROM main.results;
)sql";

Error notAJamsweepDatabase(const std::filesystem::path& path, std::int64_t application_id) {
    return Error(ErrorCode::Storage, path.string() + ": not a jamsweep database (SQLite " +
                                         "application_id " + std::to_string(application_id) + ")");
}

Error unsupportedSchema(const std::filesystem::path& path, std::int64_t version) {
    return Error(ErrorCode::Storage, path.string() + ": schema version " + std::to_string(version) +
                                         " is not supported (this jamsweep reads versions 1 to " +
                                         std::to_string(kSchemaVersion) + ")");
}

// The file a database path names: links followed, a dangling one's too (SQLite creates the
// database, and its -wal and -shm, beside the target), then canonical as far as it exists. The
// lock and the checks of what can be written go by it.
std::filesystem::path databaseFile(const std::filesystem::path& path) {
    std::error_code ec;
    std::filesystem::path p = path;
    for (int hops = 0;
         hops < 40 && std::filesystem::is_symlink(std::filesystem::symlink_status(p, ec)); ++hops) {
        const std::filesystem::path target = std::filesystem::read_symlink(p, ec);
        if (ec) break;
        p = target.is_absolute() ? target : p.parent_path() / target;
    }
    const std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
    return ec ? p : c;
}

std::filesystem::path directoryOf(const std::filesystem::path& file) {
    return file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
}

// What the file's own header settles, before SQLite opens it (and makes a -wal and -shm beside a
// WAL file): another format, another program's database, a newer schema. The main file's header
// may lag its -wal, so a version it gives that this build reads is checked again once opened.
void refuseByHeader(const std::filesystem::path& path) {
    const std::optional<DatabaseHeader> h = readDatabaseHeader(path);
    if (!h) return; // empty or short: SQLite's to judge
    if (!h->sqlite)
        throw Error(ErrorCode::Storage,
                    path.string() + ": not a jamsweep database (not an SQLite file)");
    if (h->application_id != 0 && h->application_id != kApplicationId)
        throw notAJamsweepDatabase(path, h->application_id);
    if (h->application_id == kApplicationId &&
        (h->user_version < 1 || h->user_version > kSchemaVersion))
        throw unsupportedSchema(path, h->user_version);
}

} // namespace

std::string_view statusName(TaskStatus s) {
    switch (s) {
    case TaskStatus::Pending:
        return "pending";
    case TaskStatus::Running:
        return "running";
    case TaskStatus::Done:
        return "done";
    case TaskStatus::Failed:
        return "failed";
    }
    return "?";
}

TaskStatus parseStatus(std::string_view s) {
    if (s == "pending") return TaskStatus::Pending;
    if (s == "running") return TaskStatus::Running;
    if (s == "done") return TaskStatus::Done;
    if (s == "failed") return TaskStatus::Failed;
    throw Error(ErrorCode::Storage, "unknown task status '" + std::string(s) + "' in the database");
}

std::unique_ptr<ProcessLock> ResultStore::lockForWriting(const std::filesystem::path& path) {
    std::error_code ec;
    const bool exists = std::filesystem::exists(path, ec);
    if (exists && !std::filesystem::is_regular_file(path, ec))
        throw Error(ErrorCode::Storage, path.string() + ": not a regular file");
    if (!exists && !path.parent_path().empty() &&
        !std::filesystem::is_directory(path.parent_path(), ec))
        throw Error(ErrorCode::Storage, path.string() + ": the directory does not exist");
    if (exists) refuseByHeader(path);
    refuseUnwritable(path);
    if (exists && std::filesystem::file_size(path, ec) > 0) {
        // Refuse a foreign file before anything is created beside it (the lock file).
        ResultStore probe;
        probe.m_path = path;
        probe.m_db = std::make_unique<sql::Database>(path, sql::Database::Mode::ReadOnly);
        probe.checkSchema(false);
    }
    // One lock per file, whatever path or link names it (a dangling link: its target's).
    return std::make_unique<ProcessLock>(databaseFile(path));
}

void ResultStore::refuseUnwritable(const std::filesystem::path& path) {
    // Said here, or SQLite fails on the -shm it cannot create and calls it trouble reading, or
    // "attempt to write a readonly database".
    const std::filesystem::path file = databaseFile(path);
    const std::filesystem::path dir = directoryOf(file);
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw Error(ErrorCode::Storage, path.string() + ": cannot write in its directory " +
                                            dir.string() + " (" + std::strerror(errno) +
                                            "): the database, its lock and its -wal are "
                                            "written there");
    std::error_code ec;
    if (std::filesystem::exists(file, ec) && ::access(file.c_str(), W_OK) != 0)
        throw Error(ErrorCode::Storage,
                    path.string() + ": cannot write the database (" + std::strerror(errno) + ")");
    for (const char* suffix : {"-wal", "-shm"}) {
        const std::filesystem::path side = file.string() + suffix;
        if (std::filesystem::exists(side, ec) && ::access(side.c_str(), W_OK) != 0)
            throw Error(ErrorCode::Storage,
                        path.string() + ": cannot write " + side.string() + " beside it (" +
                            std::strerror(errno) +
                            "; another user's reader may have left it: remove it once no "
                            "process has the database open)");
    }
}

ResultStore ResultStore::openForWriting(const std::filesystem::path& path) {
    return openForWriting(path, lockForWriting(path));
}

ResultStore ResultStore::openForWriting(const std::filesystem::path& path,
                                        std::unique_ptr<ProcessLock> lock) {
    if (!lock)
        throw Error(ErrorCode::Storage, path.string() + ": opened for writing without its lock");
    ResultStore store;
    store.m_path = path;
    store.m_lock = std::move(lock);
    store.m_db = std::make_unique<sql::Database>(path, sql::Database::Mode::ReadWriteCreate);
    store.checkSchema(true);
    store.m_db->exec(
        "PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON;");
    return store;
}

ResultStore ResultStore::openForReading(const std::filesystem::path& path) {
    ResultStore store;
    store.m_path = path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error(ErrorCode::Storage, path.string() + (std::filesystem::is_directory(path, ec)
                                                             ? ": a directory, not a database"
                                                             : ": no such database"));
    refuseByHeader(path);
    store.m_db = std::make_unique<sql::Database>(path, sql::Database::Mode::ReadOnly);
    try {
        store.checkSchema(false);
    } catch (const Error& e) {
        // A WAL database needs a -shm file beside it even to be read; in a directory this
        // process cannot write (a shared read-only results directory), SQLite cannot make one.
        // Then the file alone is read, as immutable (no locks, no WAL), but only when nothing
        // beside it says a writer is at work or left results not yet in the file: no -wal (even
        // empty: an open writer that has not written yet) and no -journal. SQLite keeps those
        // beside the file a link points to, so the checks look there. (Where the directory can be
        // written, only a read-only connection's locks keep a writer that starts meanwhile from
        // changing pages under the reader: it is not read immutable.)
        const int primary = e.detail() & 0xff;
        const std::filesystem::path file = databaseFile(path);
        if ((primary != SQLITE_READONLY && primary != SQLITE_CANTOPEN) ||
            access(directoryOf(file).c_str(), W_OK) == 0)
            throw;
        for (const char* suffix : {"-wal", "-journal"}) {
            const std::filesystem::path side = file.string() + suffix;
            if (std::filesystem::exists(std::filesystem::symlink_status(side, ec)))
                throw Error(ErrorCode::Storage,
                            path.string() + ": cannot be read in a directory this process " +
                                "cannot write while " + side.string() +
                                " beside it may hold results not yet in the file, or a writer " +
                                "is at work; copy both to a writable directory");
        }
        store.m_db = std::make_unique<sql::Database>(file, sql::Database::Mode::Immutable);
        store.checkSchema(false);
    }
    if (store.m_schema_version == 1) store.m_db->exec(kReadV1Sql);
    store.m_db->exec("PRAGMA query_only = ON;");
    return store;
}

void ResultStore::checkSchema(bool may_create) {
    // Reading the header first: a file that is not a database fails here, before any write.
    std::int64_t app = 0, version = 0, objects = 0;
    try {
        app = m_db->queryInt("PRAGMA application_id");
        version = m_db->queryInt("PRAGMA user_version");
        objects = m_db->queryInt("SELECT count(*) FROM sqlite_master");
    } catch (const Error& e) {
        // Only a file SQLite cannot parse is "not a database"; a lock, a permission or a
        // read-only directory is trouble reading one.
        const int primary = e.detail() & 0xff;
        const char* what = primary == SQLITE_NOTADB    ? ": not a jamsweep database ("
                           : primary == SQLITE_CORRUPT ? ": damaged, or not a jamsweep database ("
                                                       : ": cannot read the database (";
        throw Error(ErrorCode::Storage, m_path.string() + what + e.what() + ")", e.detail());
    }
    if (app == 0 && version == 0 && objects == 0) {
        if (!may_create)
            throw Error(ErrorCode::Storage, m_path.string() + ": the database is empty");
        sql::Transaction tx(*m_db);
        m_db->exec(schemaV1Sql());
        m_db->exec("PRAGMA application_id = " + std::to_string(kApplicationId) +
                   "; PRAGMA user_version = 1;");
        auto st = m_db->prepare("INSERT INTO meta(key, value) VALUES (?, ?)");
        st.bind(1, std::string("schema_version")).bind(2, std::string("1")).run();
        st.bind(1, std::string("created_at")).bind(2, utcNow()).run();
        m_db->exec(migrationV2Sql());
        m_db->exec(kMigrationV3Sql);
        m_db->exec(kMigrationV4Sql);
        m_db->exec(kMigrationV5Sql);
        m_db->exec(migrationV6Sql());
        tx.commit();
        m_schema_version = kSchemaVersion;
        return;
    }
    if (app != kApplicationId) throw notAJamsweepDatabase(m_path, app);
    if (version < 1 || version > kSchemaVersion) throw unsupportedSchema(m_path, version);
    m_schema_version = version;
    if (version < kSchemaVersion && may_create) {
        // In place, in one transaction: a failure leaves the old database as it was.
        sql::Transaction tx(*m_db);
        if (version < 2) m_db->exec(migrationV2Sql());
        if (version < 3) m_db->exec(kMigrationV3Sql);
        if (version < 4) m_db->exec(kMigrationV4Sql);
        if (version < 5) m_db->exec(kMigrationV5Sql);
        m_db->exec(migrationV6Sql());
        tx.commit();
        m_schema_version = kSchemaVersion;
    }
}

std::filesystem::path ResultStore::runsDirectory() const {
    return runsDirectoryOf(m_path);
}

std::int64_t ResultStore::upsertCampaign(const std::string& name, const std::string& file_path,
                                         const std::string& text, const std::string& hash) {
    sql::Transaction tx(*m_db);
    const std::string now = utcNow();
    auto find = m_db->prepare("SELECT id FROM campaigns WHERE name = ?");
    find.bind(1, name);
    std::int64_t id = 0;
    if (find.step()) {
        id = find.getInt(0);
        auto up = m_db->prepare("UPDATE campaigns SET file_path = ?, file_text = ?, file_hash = ?, "
                                "updated_at = ? WHERE id = ?");
        up.bind(1, file_path).bind(2, text).bind(3, hash).bind(4, now).bind(5, id).run();
    } else {
        auto ins = m_db->prepare("INSERT INTO campaigns(name, file_path, file_text, file_hash, "
                                 "created_at, updated_at) VALUES (?, ?, ?, ?, ?, ?)");
        ins.bind(1, name)
            .bind(2, file_path)
            .bind(3, text)
            .bind(4, hash)
            .bind(5, now)
            .bind(6, now)
            .run();
        id = m_db->lastInsertRowid();
    }
    tx.commit();
    return id;
}

std::int64_t ResultStore::addTask(std::int64_t campaign_id, const TaskSpec& spec) {
    sql::Transaction tx(*m_db);
    const SimulationConfig& c = spec.config;
    auto ins =
        m_db->prepare("INSERT INTO tasks(key, hash, law, n, eta, dt, skin, "
                      "equilibrate_strain, production_strain, "
                      "nu, gamma, seed, status, cost, run_file, created_at, ensemble, "
                      "pi_target, barostat_strain) "
                      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 'pending', ?, ?, ?, ?, ?, "
                      "?) ON CONFLICT(key) DO NOTHING");
    ins.bind(1, spec.key).bind(2, spec.hash).bind(3, std::string(lawName(c.law)));
    ins.bind(4, static_cast<std::int64_t>(c.n)).bind(5, c.eta).bind(6, effectiveTimeStep(c));
    ins.bind(7, c.skin).bind(8, c.equilibrate_strain).bind(9, c.production_strain);
    ins.bind(10, c.nu).bind(11, c.shear_rate).bind(12, static_cast<std::int64_t>(c.seed));
    ins.bind(13, spec.cost).bind(14, spec.run_file).bind(15, utcNow());
    const bool cp = c.ensemble == Ensemble::ConstantPressure;
    ins.bind(16, std::string(ensembleName(c.ensemble)));
    ins.bind(17, cp ? std::optional<double>(c.pi_target) : std::nullopt);
    ins.bind(18, cp ? std::optional<double>(c.barostat_strain) : std::nullopt);
    ins.run();
    auto find = m_db->prepare("SELECT id FROM tasks WHERE key = ?");
    find.bind(1, spec.key);
    if (!find.step()) throw Error(ErrorCode::Internal, "task vanished after insert");
    const std::int64_t id = find.getInt(0);
    auto link =
        m_db->prepare("INSERT OR IGNORE INTO campaign_tasks(campaign_id, task_id) VALUES (?, ?)");
    link.bind(1, campaign_id).bind(2, id).run();
    tx.commit();
    return id;
}

std::vector<RecordedMeans> ResultStore::resultsWithoutCorrelation() {
    // Before schema 6 no result has one.
    auto st = m_db->prepare(
        std::string("SELECT r.task_id, r.sigma, r.pi, r.sigma_err, r.pi_err FROM task_results r "
                    "JOIN tasks t ON t.id = r.task_id WHERE t.status = 'done'") +
        (m_schema_version >= 6 ? " AND r.sigma_pi_corr IS NULL" : "") + " ORDER BY r.task_id");
    std::vector<RecordedMeans> out;
    while (st.step()) {
        RecordedMeans m{st.getInt(0), st.getDouble(1), st.getDouble(2), {}, {}};
        if (!st.isNull(3)) m.sigma_err = st.getDouble(3);
        if (!st.isNull(4)) m.pi_err = st.getDouble(4);
        out.push_back(m);
    }
    return out;
}

void ResultStore::setSigmaPiCorrelation(std::int64_t task, double rho) {
    if (!std::isfinite(rho) || rho < -1.0 || rho > 1.0)
        throw Error(ErrorCode::Internal, "setSigmaPiCorrelation: not a correlation");
    sql::Transaction tx(*m_db);
    auto get = m_db->prepare("SELECT sigma, sigma_err, pi, pi_err FROM task_results WHERE "
                             "task_id = ?");
    get.bind(1, task);
    if (!get.step())
        throw Error(ErrorCode::Internal,
                    "setSigmaPiCorrelation: no result " + std::to_string(task));
    std::optional<double> friction_err;
    if (!get.isNull(1) && !get.isNull(3) && get.getDouble(2) > 0.0) {
        const double e = frictionError(get.getDouble(0), get.getDouble(1), get.getDouble(2),
                                       get.getDouble(3), rho);
        if (std::isfinite(e)) friction_err = e;
    }
    auto up = m_db->prepare(
        "UPDATE task_results SET sigma_pi_corr = ?, friction_err = ? WHERE task_id = ?");
    up.bind(1, rho).bind(2, friction_err).bind(3, task).run();
    tx.commit();
}

std::vector<TaskRow> ResultStore::campaignTasks(std::int64_t campaign_id) {
    auto st = m_db->prepare(
        "SELECT t.id, t.key, t.hash, t.law, t.n, t.eta, t.dt, t.skin, t.equilibrate_strain, "
        "t.production_strain, t.nu, t.gamma, t.seed, t.status, t.attempts, t.error, t.cost, "
        "t.run_file, t.wall_s, t.ensemble, t.pi_target, t.barostat_strain "
        "FROM tasks t JOIN campaign_tasks ct ON ct.task_id = t.id "
        "WHERE ct.campaign_id = ? ORDER BY t.id");
    st.bind(1, campaign_id);
    std::vector<TaskRow> rows;
    while (st.step()) {
        TaskRow r;
        r.id = st.getInt(0);
        r.spec.key = st.getText(1);
        r.spec.hash = st.getText(2);
        SimulationConfig& c = r.spec.config;
        c.law = parseLaw(st.getText(3));
        c.n = static_cast<std::size_t>(st.getInt(4));
        c.eta = st.getDouble(5);
        c.dt = st.getDouble(6);
        c.skin = st.getDouble(7);
        c.equilibrate_strain = st.getDouble(8);
        c.production_strain = st.getDouble(9);
        c.nu = st.getDouble(10);
        c.shear_rate = st.getDouble(11);
        c.seed = static_cast<std::uint64_t>(st.getInt(12));
        r.status = parseStatus(st.getText(13));
        r.attempts = static_cast<int>(st.getInt(14));
        r.error = st.getText(15);
        r.spec.cost = st.getDouble(16);
        r.spec.run_file = st.getText(17);
        if (!st.isNull(18)) r.wall_s = st.getDouble(18);
        c.ensemble = parseEnsemble(st.getText(19));
        if (!st.isNull(20)) c.pi_target = st.getDouble(20);
        if (!st.isNull(21)) c.barostat_strain = st.getDouble(21);
        rows.push_back(std::move(r));
    }
    return rows;
}

std::vector<StoredCampaign> ResultStore::campaigns() {
    auto st = m_db->prepare(
        "SELECT id, name, file_path, file_text, file_hash FROM campaigns ORDER BY id");
    std::vector<StoredCampaign> out;
    while (st.step())
        out.push_back({st.getInt(0), st.getText(1), st.getText(2), st.getText(3), st.getText(4)});
    return out;
}

std::vector<CampaignStatus> ResultStore::status() {
    auto st = m_db->prepare(
        "SELECT c.name, "
        "sum(t.status = 'pending'), sum(t.status = 'running'), sum(t.status = 'done'), "
        "sum(t.status = 'failed'), "
        "total(CASE WHEN t.status IN ('pending', 'running') THEN t.cost END), "
        "total(CASE WHEN t.status = 'done' THEN t.cost END), "
        "total(CASE WHEN t.status = 'done' THEN t.wall_s END), coalesce(min(t.law), '') "
        "FROM campaigns c LEFT JOIN campaign_tasks ct ON ct.campaign_id = c.id "
        "LEFT JOIN tasks t ON t.id = ct.task_id GROUP BY c.id ORDER BY c.id");
    std::vector<CampaignStatus> out;
    while (st.step()) {
        CampaignStatus s;
        s.name = st.getText(0);
        s.pending = st.getInt(1), s.running = st.getInt(2), s.done = st.getInt(3),
        s.failed = st.getInt(4);
        s.remaining_cost = st.getDouble(5), s.done_cost = st.getDouble(6),
        s.done_wall_s = st.getDouble(7);
        s.law = st.getText(8);
        out.push_back(s);
    }
    return out;
}

int ResultStore::unlinkTasksNotIn(std::int64_t campaign_id, const std::vector<std::string>& keys) {
    sql::Transaction tx(*m_db);
    m_db->exec("CREATE TEMP TABLE IF NOT EXISTS current_keys (key TEXT PRIMARY KEY); DELETE FROM "
               "current_keys;");
    auto ins = m_db->prepare("INSERT OR IGNORE INTO current_keys(key) VALUES (?)");
    for (const std::string& k : keys)
        ins.bind(1, k).run();
    auto del =
        m_db->prepare("DELETE FROM campaign_tasks WHERE campaign_id = ? AND task_id IN "
                      "(SELECT id FROM tasks WHERE key NOT IN (SELECT key FROM current_keys))");
    del.bind(1, campaign_id).run();
    const int n = m_db->changes();
    m_db->exec("DELETE FROM current_keys");
    tx.commit();
    return n;
}

int ResultStore::resetInterrupted() {
    sql::Transaction tx(*m_db);
    // The dead process's last segment was never recorded: the task's CPU time is unknown from
    // now on (a non-NULL wall_s with a NULL cpu_s keeps it so, see kAddCpuSql).
    m_db->exec("UPDATE tasks SET status = 'pending', wall_s = coalesce(wall_s, 0), cpu_s = NULL "
               "WHERE status = 'running'");
    const int n = m_db->changes();
    tx.commit();
    return n;
}

int ResultStore::retryFailed(std::int64_t campaign_id, int max_attempts) {
    sql::Transaction tx(*m_db);
    auto st = m_db->prepare(
        "UPDATE tasks SET status = 'pending' WHERE status = 'failed' AND "
        "(SELECT count(*) FROM task_errors e WHERE e.task_id = tasks.id) < ? AND id IN "
        "(SELECT task_id FROM campaign_tasks WHERE campaign_id = ?)");
    st.bind(1, max_attempts).bind(2, campaign_id).run();
    const int n = m_db->changes();
    tx.commit();
    return n;
}

void ResultStore::markRunning(std::int64_t task, const std::string& host,
                              const std::string& code_version) {
    sql::Transaction tx(*m_db);
    auto st = m_db->prepare("UPDATE tasks SET status = 'running', attempts = attempts + 1, "
                            "started_at = ?, host = ?, code_version = ? WHERE id = ?");
    st.bind(1, utcNow()).bind(2, host).bind(3, code_version).bind(4, task).run();
    tx.commit();
}

void ResultStore::markDone(std::int64_t task, const SimulationResult& r, double wall_s,
                           std::optional<double> cpu_s, std::optional<double> run_cpu_s) {
    double gamma = 0.0;
    {
        auto g = m_db->prepare("SELECT gamma FROM tasks WHERE id = ?");
        g.bind(1, task);
        if (!g.step())
            throw Error(ErrorCode::Internal, "markDone: no task " + std::to_string(task));
        gamma = g.getDouble(0);
    }
    std::string cols = "task_id", marks = "?";
    for (auto name : kObservableNames) {
        const std::string n(name);
        cols += ", " + n + ", " + n + "_err, " + n + "_neff";
        marks += ", ?, ?, ?";
    }
    cols += ", strain, steps, samples, errors_converged, inertial_number, inertial_number_err, "
            "friction, friction_err, particle_steps_per_s, recorded_at, nu, nu_err, nu_neff, "
            "sigma_pi_corr";
    marks += ", ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?";
    sql::Transaction tx(*m_db);
    auto st =
        m_db->prepare("INSERT OR REPLACE INTO task_results(" + cols + ") VALUES (" + marks + ")");
    int k = 1;
    st.bind(k++, task);
    bool converged = true;
    auto finite = [](double v) {
        return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
    };
    for (const Estimate& e : r.estimates) {
        st.bind(k++, e.mean);
        st.bind(k++, finite(e.error));
        st.bind(k++, e.effective_samples);
        converged = converged && e.converged;
    }
    if (r.nu) converged = converged && r.nu->converged;
    const Estimate& sig = r[kSigma];
    const Estimate& pi = r[kPi];
    // I = Gamma / sqrt(Pi) and mu = Sigma / Pi; errors propagated to first order.
    std::optional<double> inertial, inertial_err, friction, friction_err;
    if (pi.mean > 0.0) {
        inertial = gamma / std::sqrt(pi.mean);
        inertial_err = finite(*inertial * 0.5 * pi.error / pi.mean);
        friction = sig.mean / pi.mean;
        friction_err =
            finite(frictionError(sig.mean, sig.error, pi.mean, pi.error, r.sigma_pi_correlation));
    }
    st.bind(k++, r.strain);
    st.bind(k++, static_cast<std::int64_t>(r.steps));
    st.bind(k++, static_cast<std::int64_t>(sig.samples));
    st.bind(k++, converged ? 1 : 0);
    for (const auto& v : {inertial, inertial_err, friction, friction_err})
        st.bind(k++, v);
    st.bind(k++, r.particle_steps_per_s);
    st.bind(k++, utcNow());
    // the measured volume fraction of a constant-pressure run; NULL at constant volume
    st.bind(k++, r.nu ? finite(r.nu->mean) : std::nullopt);
    st.bind(k++, r.nu ? finite(r.nu->error) : std::nullopt);
    st.bind(k++, r.nu ? std::optional<double>(r.nu->effective_samples) : std::nullopt);
    st.bind(k++, finite(r.sigma_pi_correlation));
    st.run();
    auto up = m_db->prepare(std::string("UPDATE tasks SET status = 'done', error = NULL, "
                                        "finished_at = ?1, wall_s = coalesce(wall_s, 0) + ?3, ") +
                            kAddCpuSql + " WHERE id = ?4");
    up.bind(1, utcNow()).bind(2, cpu_s).bind(3, wall_s).bind(4, task).bind(9, run_cpu_s).run();
    tx.commit();
}

void ResultStore::markFailed(std::int64_t task, const std::string& error, double wall_s,
                             std::optional<double> cpu_s) {
    sql::Transaction tx(*m_db);
    auto up = m_db->prepare(std::string("UPDATE tasks SET status = 'failed', error = ?1, "
                                        "finished_at = ?3, wall_s = coalesce(wall_s, 0) + ?4, ") +
                            kAddCpuSql + " WHERE id = ?5");
    // no run CPU time (?9): a failed segment's work is not kept, so its CPU time is added
    up.bind(1, error).bind(2, cpu_s).bind(3, utcNow()).bind(4, wall_s).bind(5, task);
    up.bind(9, std::optional<double>()).run();
    auto log = m_db->prepare("INSERT INTO task_errors(task_id, attempt, error, at) "
                             "SELECT id, attempts, ?, ? FROM tasks WHERE id = ?");
    log.bind(1, error).bind(2, utcNow()).bind(3, task).run();
    tx.commit();
}

void ResultStore::markInterrupted(std::int64_t task, double wall_s, std::optional<double> cpu_s,
                                  std::optional<double> run_cpu_s) {
    sql::Transaction tx(*m_db);
    auto up = m_db->prepare(std::string("UPDATE tasks SET status = 'pending', wall_s = "
                                        "coalesce(wall_s, 0) + ?1, ") +
                            kAddCpuSql + " WHERE id = ?3 AND status = 'running'");
    up.bind(1, wall_s).bind(2, cpu_s).bind(3, task).bind(9, run_cpu_s).run();
    tx.commit();
}

std::vector<FinishedTaskTime> ResultStore::recentFinishedTaskTimes(int per_law,
                                                                   const std::string& machine) {
    std::vector<FinishedTaskTime> out;
    if (m_schema_version < 5) return out;
    // A process's row ends at its last heartbeat (every 60 s) or its end: a task it finished
    // after its last heartbeat, before it was killed, counts within 2 minutes of it. The task
    // must have finished under a process of that machine and of no other (an MPI run's row names
    // rank 0's machine, not the workers': it counts as another), and have run whole in its last
    // segment: its CPU time, which a run continued from a checkpoint carries over from earlier
    // segments (perhaps on another machine), fits in that segment's wall time (one thread's CPU
    // time cannot exceed it; 2 s for the whole-second timestamps, 1% for the clocks).
    auto within = [](const std::string& p) {
        return "julianday(t.finished_at) BETWEEN julianday(" + p + ".started_at) AND julianday(" +
               "coalesce(" + p + ".ended_at, " + p + ".last_seen_at)) + 2.0 / 1440";
    };
    const std::string on_machine =
        machine.empty()
            ? std::string()
            : " AND EXISTS (SELECT 1 FROM processes p WHERE p.machine = ?2 AND p.command NOT "
              "LIKE '%--mpi%' AND " +
                  within("p") +
                  ") AND NOT EXISTS (SELECT 1 FROM processes q WHERE (q.machine IS NOT ?2 OR "
                  "q.command LIKE '%--mpi%') AND " +
                  within("q") +
                  ") AND t.started_at IS NOT NULL AND t.cpu_s <= (julianday(t.finished_at) - "
                  "julianday(t.started_at)) * 86400 * 1.01 + 2";
    auto st = m_db->prepare(
        "SELECT law, cost, cpu_s, finished_at FROM (SELECT t.law, t.cost, t.cpu_s, "
        "t.finished_at, row_number() OVER (PARTITION BY t.law ORDER BY t.finished_at DESC, t.id "
        "DESC) AS k FROM tasks t WHERE t.status = 'done' AND t.cpu_s > 0" +
        on_machine + ") WHERE k <= ?1 ORDER BY finished_at DESC");
    st.bind(1, static_cast<std::int64_t>(per_law));
    if (!machine.empty()) st.bind(2, machine);
    while (st.step())
        out.push_back({st.getText(0), st.getDouble(1), st.getDouble(2), st.getText(3)});
    return out;
}

} // namespace jamsweep
