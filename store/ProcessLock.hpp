#pragma once
// One writer per database: an exclusive flock(2) on "<db>.lock", held for the life of the
// object. The kernel drops it when the process dies, kill -9 included, so a stale lock cannot
// block a resume.
#include <filesystem>

namespace jamsweep {

class ProcessLock {
public:
    // Throws Error(Storage) naming the holder's pid when another process holds the lock.
    explicit ProcessLock(const std::filesystem::path& database);
    ~ProcessLock();
    ProcessLock(const ProcessLock&) = delete;
    ProcessLock& operator=(const ProcessLock&) = delete;

    static std::filesystem::path lockPath(const std::filesystem::path& database);
    // Whether a process holds the lock of this database now. Creates nothing (a lock file that is
    // not there is not held); takes a shared lock for a moment when none is held.
    static bool isHeld(const std::filesystem::path& database);

private:
    int m_fd = -1;
};

} // namespace jamsweep
