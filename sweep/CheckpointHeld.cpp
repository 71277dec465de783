#include "sweep/CheckpointHeld.hpp"

#include <algorithm>
#include <system_error>

#include "engine/Error.hpp"
#include "store/RunFile.hpp"

namespace jamsweep {

double checkpointHeld(const std::filesystem::path& runs_directory, const TaskRow& task) {
    const std::filesystem::path path = runs_directory / task.spec.run_file;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return 0.0;
    try {
        const RunFileProgress p = RunFile::readProgress(path);
        if (p.task_key != task.spec.key || !p.checkpoint_step || *p.checkpoint_step == 0)
            return 0.0;
        return std::min(task.spec.cost, static_cast<double>(task.spec.config.n) *
                                            static_cast<double>(*p.checkpoint_step));
    } catch (const Error&) {
        return 0.0; // unreadable: the run starts it again, as it would
    }
}

} // namespace jamsweep
