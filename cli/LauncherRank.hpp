#pragma once
// This process's rank among those mpirun or srun started, from the launcher's environment (read
// before, and without, MPI_Init): Open MPI's OMPI_COMM_WORLD_*, PMIx's PMIX_*, or PMI's PMI_*.
// (Not Slurm's own SLURM_PROCID and SLURM_NTASKS: a batch script's plain `jamsweep run` has
// them too, from its allocation, without being one of several ranks.)
#include <cstdlib>
#include <optional>
#include <string>

namespace jamsweep::cli {

struct LauncherRank {
    int rank = 0;
    int size = 0;         // 0: no size variable (Slurm's PMIx plugin may set the rank alone)
    std::string variable; // the size variable it was read from, as an error names it
};

inline std::optional<LauncherRank> launcherRank() {
    std::optional<LauncherRank> out;
    for (const char* rank : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
        if (const char* r = std::getenv(rank)) {
            out = LauncherRank{std::atoi(r), 0, {}};
            break;
        }
    // The largest size any launcher variable gives: several ranks if any says so.
    for (const char* size : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
        if (const char* s = std::getenv(size); s && std::atoi(s) > (out ? out->size : 0)) {
            if (!out) out = LauncherRank{};
            out->size = std::atoi(s);
            out->variable = size;
        }
    return out;
}

} // namespace jamsweep::cli
