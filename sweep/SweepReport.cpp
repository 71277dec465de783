#include "sweep/SweepReport.hpp"

#include "sweep/TaskRunner.hpp"

namespace jamsweep {

void recordOutcome(ResultStore& store, std::int64_t task_id, const TaskOutcome& o,
                   SweepReport& report) {
    report.busy_s += o.wall_s;
    report.cpu_s += o.cpu_s;
    report.resumed += o.resumed ? 1 : 0;
    switch (o.kind) {
    case TaskOutcome::Kind::Done:
        store.markDone(task_id, o.result, o.wall_s, o.cpu_s, o.run_cpu_s);
        ++report.done;
        break;
    case TaskOutcome::Kind::Failed:
        store.markFailed(task_id, o.error, o.wall_s, o.cpu_s);
        ++report.failed;
        break;
    case TaskOutcome::Kind::Interrupted:
        store.markInterrupted(task_id, o.wall_s, o.cpu_s, o.run_cpu_s);
        ++report.interrupted;
        break;
    }
}

} // namespace jamsweep
