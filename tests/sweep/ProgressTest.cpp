// The progress line's ETA counts only the work this process did: a task resumed from a checkpoint
// near its end must not make the sweep look fast (it did, before: the ETA after a resume was
// minutes where hours were left).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "sweep/Progress.hpp"
#include "sweep/TaskRunner.hpp"

using namespace jamsweep;

namespace {

std::vector<TaskRow> twoTasks() {
    std::vector<TaskRow> tasks(2);
    for (TaskRow& t : tasks) {
        t.spec.config.equilibrate_strain = 2.0;
        t.spec.config.production_strain = 8.0;
        t.spec.cost = 1e9;
    }
    return tasks;
}

// What the progress object has written to its file so far.
std::string written(std::FILE* f) {
    std::fflush(f);
    std::rewind(f);
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, f))
        out += buf;
    return out;
}

std::string lastLine(const std::string& text) {
    const std::size_t end = text.find_last_not_of('\n');
    const std::size_t start = text.rfind('\n', end);
    return text.substr(start == std::string::npos ? 0 : start + 1, end - start);
}

} // namespace

TEST(Progress, TheEtaIgnoresWorkAResumedTaskBroughtWithIt) {
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    const std::vector<TaskRow> tasks = twoTasks();
    std::vector<std::atomic<double>> strain(tasks.size());
    Progress p(f, /*live=*/false, /*log_interval_s=*/0.0);
    p.begin(tasks, 1);
    p.started(0);
    strain[0] = 9.0; // resumed from a checkpoint at 90%: no work of this process yet
    p.tick(strain);
    std::string line = lastLine(written(f));
    EXPECT_NE(line.find("strain 9.00/10"), std::string::npos) << line;
    EXPECT_NE(line.find("ETA ?"), std::string::npos) << line;
    strain[0] = 9.5; // now this process has done 5% of a task, and 1.05 tasks are left
    p.tick(strain);
    line = lastLine(written(f));
    EXPECT_EQ(line.find("ETA ?"), std::string::npos) << line;
    std::fclose(f);
}

TEST(Progress, AResumedTaskThatEndsBeforeAnyTickCountsOnlyWhatWasRunHere) {
    // Its run file already held the end state: it finishes at once, before any progress line
    // could see it run, and brings no work of this process with it.
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    std::vector<TaskRow> tasks = twoTasks();
    for (TaskRow& t : tasks)
        t.spec.config.shear_rate = 1e-2, t.spec.config.dt = 0.05; // 5e-4 strain per step
    std::vector<std::atomic<double>> strain(tasks.size());
    Progress p(f, /*live=*/false, /*log_interval_s=*/0.0);
    p.begin(tasks, 1);
    p.started(0);
    TaskOutcome o;
    o.kind = TaskOutcome::Kind::Done;
    o.resumed = true;
    o.resumed_step = 20000; // strain 10 of 10
    p.finished(0, o);
    p.started(1);
    p.tick(strain);
    std::string line = lastLine(written(f));
    EXPECT_NE(line.find("[1/2 done, 1 running"), std::string::npos) << line;
    EXPECT_NE(line.find("ETA ?"), std::string::npos) << line;
    // The other task's work counts from where it was first seen.
    strain[1] = 0.01;
    p.tick(strain);
    strain[1] = 1.0;
    p.tick(strain);
    line = lastLine(written(f));
    EXPECT_EQ(line.find("ETA ?"), std::string::npos) << line;
    std::fclose(f);
}

// A task runs on one slot: with a large task running beside a small one, the ETA is at least the
// large task's rest at the pace of one slot, not the work left spread over both slots. The clock
// is the test's, so that the ETA is exact whatever the machine's load.
TEST(Progress, TheEtaIsNoShorterThanTheLargestTaskLeftOnOneSlot) {
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    std::vector<TaskRow> tasks = twoTasks();
    tasks[0].spec.cost = 10e9; // ten times the other
    std::vector<std::atomic<double>> strain(tasks.size());
    Progress::TimePoint now{};
    Progress p(f, /*live=*/false, /*log_interval_s=*/0.0, [&now] { return now; });
    p.begin(tasks, 2);
    p.started(0);
    p.started(1);
    strain[0] = strain[1] = 1e-9; // first seen fresh (the first strain a task reports is its start)
    p.tick(strain);
    now += std::chrono::seconds(10);
    // In 10 s: 5% of the large task and half of the small one, 0.5e9 each, on two slots.
    strain[0] = 0.5, strain[1] = 5.0;
    p.tick(strain);
    const std::string line = lastLine(written(f));
    std::fclose(f);
    // One slot does 0.5e9 in 10 s: the large task's 9.5e9 left take 190 s. Spread over both
    // slots, the 10e9 left would take 100 s.
    EXPECT_TRUE(line.ends_with("ETA 3m10s")) << line;
}
