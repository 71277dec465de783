#pragma once
// The machine this process runs on, as the processes table records it (schema 4) and `status`
// matches it: host names (often just "vm") do not tell two machines apart.
#include <string>

namespace jamsweep::cli {

// The processor model and the CPUs this process may use, e.g. "AMD EPYC, 2 CPUs". Empty where
// /proc/cpuinfo says nothing and the CPU count is unknown.
std::string machineDescription();

} // namespace jamsweep::cli
