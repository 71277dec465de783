// The scheduler's writer loop advances the process's heartbeat while tasks run: a process killed
// mid-sweep is then known to have run until its last beat, not just to have started.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "store/ProcessLog.hpp"
#include "store/ProcessRecord.hpp"
#include "store/UtcTime.hpp"
#include "sweep/CampaignRun.hpp"
#include "sweep/Scheduler.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

TEST(Scheduler, AdvancesTheProcessHeartbeatWhileTasksRun) {
    const fs::path dir =
        fs::temp_directory_path() / ("jamsweep-scheduler-beat-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // One task far longer than the test: it is stopped after 2.5 s and checkpointed.
    Campaign c = parseCampaign(R"([campaign]
name = "beat"
[model]
n = 256
[run]
equilibrate_strain = 1.0
production_strain = 500.0
[grid]
nu = [0.62]
gamma = [1e-3]
)",
                               "beat.toml");
    ResultStore store = ResultStore::openForWriting(dir / "beat.sqlite");
    const PreparedCampaign prepared = prepareCampaign(store, c);
    ASSERT_EQ(prepared.open.size(), 1u);
    ProcessRecord record(store, ProcessInfo{}, /*heartbeat_s=*/0.0);
    std::atomic<bool> stop{false};
    SweepOptions options;
    options.threads = 1;
    options.stop = &stop;
    options.heartbeat = [&record] { record.beat(); };
    std::thread stopper([&stop] {
        std::this_thread::sleep_for(std::chrono::milliseconds(2500));
        stop = true;
    });
    const SweepReport report = runSweep(store, prepared.open, options);
    stopper.join();
    EXPECT_EQ(report.interrupted, 1);
    const auto rows = listProcesses(store);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_FALSE(rows[0].ended_at); // the sweep does not close the record; the process does
    const auto started = parseUtc(rows[0].started_at), seen = parseUtc(rows[0].last_seen_at);
    ASSERT_TRUE(started && seen);
    // 2.5 s went by inside the sweep; timestamps are whole seconds.
    EXPECT_GE(*seen - *started, 2) << rows[0].started_at << " .. " << rows[0].last_seen_at;
    fs::remove_all(dir);
}
