#pragma once
// This process's rank among those mpirun or srun started, from the launcher's environment (read
// before, and without, MPI_Init): Open MPI's OMPI_COMM_WORLD_*, PMIx's PMIX_*, or PMI's PMI_*.
#include <cstdlib>
#include <optional>
#include <string>

namespace jamsweep::cli {

struct LauncherRank {
    int rank = 0, size = 1;
    std::string variable; // the size variable it was read from, as an error names it
};

inline std::optional<LauncherRank> launcherRank() {
    const std::pair<const char*, const char*> names[] = {
        {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"},
        {"PMIX_RANK", "PMIX_SIZE"},
        {"PMI_RANK", "PMI_SIZE"}};
    for (const auto& [rank, size] : names) {
        const char* s = std::getenv(size);
        if (!s) continue;
        const char* r = std::getenv(rank);
        return LauncherRank{r ? std::atoi(r) : 0, std::atoi(s), size};
    }
    return std::nullopt;
}

} // namespace jamsweep::cli
