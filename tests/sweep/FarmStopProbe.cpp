// A two-rank farm with a stop that comes at the worst moment, for MpiFarmTest:
//   mpirun -n 2 farm_stop_probe <dir> coordinator|worker
// runs <dir>/c.toml's tasks on one one-slot worker and prints "ran <n>" for the worker.
// - coordinator: rank 0's stop flag is set while it handles the first task's outcome (from inside
//   the progress line that outcome prints, through a FILE* of our own), that is after the pass's
//   first check of the flag and before it hands the freed slot the next task. It must hand out
//   nothing more.
// - worker: rank 1's flag is set before it reads its first assignment (as by a signal that comes
//   while the assignment is on the wire). It must give the task back untouched: no run file.
#include <stdio.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "engine/Error.hpp"
#include "store/ResultStore.hpp"
#include "sweep/Campaign.hpp"
#include "sweep/CampaignRun.hpp"
#include "sweep/MpiFarm.hpp"
#include "sweep/MpiSession.hpp"
#include "sweep/Progress.hpp"

using namespace jamsweep;

namespace {

// The progress output: copied to stderr, and the stop flag set at the first "done" line.
ssize_t stopAtFirstDone(void* cookie, const char* buf, size_t size) {
    auto* stop = static_cast<std::atomic<bool>*>(cookie);
    const std::string text(buf, size);
    if (text.find("done   ") != std::string::npos) stop->store(true);
    std::fwrite(buf, 1, size, stderr);
    return static_cast<ssize_t>(size);
}

int coordinator(const std::filesystem::path& dir, bool stop_here) {
    ResultStore store = ResultStore::openForWriting(dir / "probe.sqlite");
    const PreparedCampaign prepared = prepareCampaign(store, loadCampaign(dir / "c.toml"));
    std::atomic<bool> stop{false}, never{false};
    cookie_io_functions_t io{};
    io.write = stopAtFirstDone;
    std::FILE* out = fopencookie(&stop, "w", io);
    if (!out) throw Error(ErrorCode::Internal, "fopencookie failed");
    Progress progress(out, /*live=*/false);
    FarmOptions fo;
    FarmCoordinator farm(2, fo);
    SweepOptions so;
    so.checkpoint_interval_s = 0.1;
    so.progress = &progress;
    so.stop = stop_here ? &stop : &never;
    const SweepReport r = farm.run(store, prepared.open, so);
    farm.shutdown();
    std::fclose(out);
    std::printf("done %d interrupted %d\n", r.done, r.interrupted);
    return 0;
}

int worker(bool stop_here) {
    std::atomic<bool> stop{stop_here};
    FarmOptions fo;
    fo.threads = 1;
    // Longer than the probe: a heartbeat saying "stopping" that reached rank 0 before it handed
    // out the first task (a slow start of rank 0) would leave nothing to give back.
    fo.heartbeat_interval_s = 60.0;
    fo.stop = &stop;
    std::printf("ran %d\n", serveFarm(fo));
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: farm_stop_probe <dir> coordinator|worker\n");
        return 2;
    }
    const std::string mode = argv[2];
    try {
        MpiSession session;
        std::setvbuf(stdout, nullptr, _IOLBF, 0);
        if (session.rank() == 0) return coordinator(argv[1], mode == "coordinator");
        return worker(mode == "worker");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "farm_stop_probe: %s\n", e.what());
        return 1;
    }
}
