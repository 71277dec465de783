#pragma once
// How much of an unfinished task its run file's checkpoint already holds: the work a resumed run
// does not redo. status subtracts it from what is left; run counts the tasks that continue.
#include <filesystem>

#include "store/ResultStore.hpp"

namespace jamsweep {

// Particle-steps held (n × the checkpoint's step, at most the task's cost); 0 when the task has
// no run file, the file has no checkpoint, cannot be read or belongs to another task.
double checkpointHeld(const std::filesystem::path& runs_directory, const TaskRow& task);

} // namespace jamsweep
