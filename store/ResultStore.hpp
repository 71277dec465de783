#pragma once
// The campaign database (SQLite, WAL, one writer): campaigns, tasks and their states, results and
// provenance. docs/schema.md documents the tables. A process opens it for writing (and holds the
// ProcessLock) or read-only; workers never open it, they hand their results to the writer.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/SimulationConfig.hpp"
#include "engine/SimulationResult.hpp"
#include "store/Database.hpp"
#include "store/ProcessLock.hpp"

namespace jamsweep {

// 2 adds constant-pressure tasks, 3 the processes table, 4 processes.machine, 5 tasks.cpu_s, 6
// task_results.sigma_pi_corr; an older database is migrated when opened for writing
// (docs/schema.md).
inline constexpr std::int64_t kSchemaVersion = 6;
inline constexpr std::int64_t kApplicationId = 0x4A4D5357; // "JMSW"

enum class TaskStatus { Pending, Running, Done, Failed };
std::string_view statusName(TaskStatus s);
TaskStatus parseStatus(std::string_view s);

// What identifies and describes a task; the key and hash come from the sweep layer.
struct TaskSpec {
    std::string key, hash;
    SimulationConfig config; // dt resolved
    double cost = 0.0;       // expected particle-steps
    std::string run_file;    // relative to the runs directory
};

struct TaskRow {
    std::int64_t id = 0;
    TaskSpec spec;
    TaskStatus status = TaskStatus::Pending;
    int attempts = 0;
    std::string error;
    std::optional<double> wall_s;
};

struct RecordedMeans {
    std::int64_t task = 0;
    double sigma = 0.0, pi = 0.0;
    std::optional<double> sigma_err, pi_err; // as recorded (NULL for a run too short for one)
};

struct StoredCampaign {
    std::int64_t id = 0;
    std::string name, file_path, text, hash;
};

struct CampaignStatus {
    std::string name;
    std::int64_t pending = 0, running = 0, done = 0, failed = 0;
    double remaining_cost = 0.0; // particle-steps of the pending and running tasks
    double done_cost = 0.0, done_wall_s = 0.0;
    std::string law; // of the campaign's tasks (one law per campaign file); empty if none
};

// A finished task's expected particle-steps and the CPU time its threads got over all its
// segments and attempts (schema 5; tasks with a segment before it have none).
struct FinishedTaskTime {
    std::string law;
    double cost = 0.0;
    double cpu_s = 0.0;
    std::string finished_at;
};

class ResultStore {
public:
    // Opens (creating it if missing) for writing, taking the database's process lock.
    static ResultStore openForWriting(const std::filesystem::path& path);
    // The checks openForWriting makes before it creates anything (a regular file in an existing
    // directory, not a foreign file), then the process lock; nothing else is written. A run over
    // several databases takes every lock this way before it opens any of them.
    static std::unique_ptr<ProcessLock> lockForWriting(const std::filesystem::path& path);
    // Refuses (Error(Storage), naming which) a database this process could not write: the file,
    // its directory (the lock, -wal and -shm go there) or a -wal/-shm beside it. A writer checks
    // this before it reads anything: a read-only connection would leave a -wal and -shm of its
    // own beside a file it cannot write.
    static void refuseUnwritable(const std::filesystem::path& path);
    // Opens with a lock lockForWriting took for the same path.
    static ResultStore openForWriting(const std::filesystem::path& path,
                                      std::unique_ptr<ProcessLock> lock);
    // Opens an existing database read-only; never changes the file.
    static ResultStore openForReading(const std::filesystem::path& path);

    std::int64_t upsertCampaign(const std::string& name, const std::string& file_path,
                                const std::string& text, const std::string& hash);
    // Inserts the task unless its key is known, and links it to the campaign. Returns its id.
    std::int64_t addTask(std::int64_t campaign_id, const TaskSpec& spec);

    std::vector<TaskRow> campaignTasks(std::int64_t campaign_id);
    // Drops the campaign's links to tasks whose keys are not listed (an edited campaign file);
    // the tasks and their results stay in the database. Returns how many were dropped.
    int unlinkTasksNotIn(std::int64_t campaign_id, const std::vector<std::string>& keys);
    // Finished tasks whose result has no Sigma-Pi correlation (recorded before schema 6, or run
    // from a checkpoint without it), with their recorded means of Sigma and Pi.
    std::vector<RecordedMeans> resultsWithoutCorrelation();
    // Records a finished task's Sigma-Pi correlation, and its friction error narrowed with it.
    void setSigmaPiCorrelation(std::int64_t task, double rho);
    std::vector<StoredCampaign> campaigns();
    std::vector<CampaignStatus> status();

    // running -> pending: tasks of a process that died. Only safe under the process lock.
    int resetInterrupted();
    // failed -> pending while the task has failed fewer than max_attempts times.
    int retryFailed(std::int64_t campaign_id, int max_attempts);

    void markRunning(std::int64_t task, const std::string& host, const std::string& code_version);
    // wall_s: this process's time on the task, added to the task's total. run_cpu_s, when given:
    // the CPU time of the run whose state this segment ends with, as its checkpoints carried it;
    // it replaces the task's CPU time (a killed process's work after its last checkpoint, and a
    // run discarded before, are left out, while wall_s counts them). Otherwise cpu_s, the CPU
    // time this segment's thread got, is added; not measured (nullopt), or a segment before
    // schema 5, and the task's CPU time is unknown (NULL) until a run_cpu_s comes.
    void markDone(std::int64_t task, const SimulationResult& result, double wall_s,
                  std::optional<double> cpu_s = std::nullopt,
                  std::optional<double> run_cpu_s = std::nullopt);
    void markFailed(std::int64_t task, const std::string& error, double wall_s = 0.0,
                    std::optional<double> cpu_s = std::nullopt);
    void markInterrupted(std::int64_t task, double wall_s = 0.0,
                         std::optional<double> cpu_s = std::nullopt,
                         std::optional<double> run_cpu_s = std::nullopt);
    // The done tasks with a known CPU time, the `per_law` most recently finished of each law
    // (none before schema 5), newest first. With a machine (as processes.machine records it),
    // only those that ran whole on it: finished under a process of that machine (not under MPI)
    // and of no other, in one segment (not continued from an earlier one's checkpoint). A rate
    // measured on another machine can differ several-fold.
    std::vector<FinishedTaskTime> recentFinishedTaskTimes(int per_law,
                                                          const std::string& machine = "");

    sql::Database& database() noexcept { return *m_db; }
    const std::filesystem::path& path() const noexcept { return m_path; }
    // The file's schema version: kSchemaVersion, or older (1 to 5) for a file opened read-only.
    std::int64_t schemaVersion() const noexcept { return m_schema_version; }
    // <db stem>.runs/ beside the database: the HDF5 run files.
    std::filesystem::path runsDirectory() const;

private:
    ResultStore() = default;
    void checkSchema(bool may_create);

    std::filesystem::path m_path;
    std::unique_ptr<ProcessLock> m_lock;
    std::unique_ptr<sql::Database> m_db;
    std::int64_t m_schema_version = kSchemaVersion;
};

} // namespace jamsweep
