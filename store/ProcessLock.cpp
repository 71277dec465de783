#include "store/ProcessLock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "engine/Error.hpp"

namespace jamsweep {

std::filesystem::path ProcessLock::lockPath(const std::filesystem::path& database) {
    return database.string() + ".lock";
}

bool ProcessLock::isHeld(const std::filesystem::path& database) {
    const std::filesystem::path path = lockPath(database);
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
    ::close(fd); // and with it the shared lock, if it was taken
    return held;
}

ProcessLock::ProcessLock(const std::filesystem::path& database) {
    const std::filesystem::path path = lockPath(database);
    m_fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (m_fd < 0)
        throw Error(ErrorCode::Storage,
                    path.string() + ": cannot open the lock file: " + std::strerror(errno));
    if (::flock(m_fd, LOCK_EX | LOCK_NB) != 0) {
        char buf[320] = {};
        const ssize_t got = ::pread(m_fd, buf, sizeof buf - 1, 0);
        ::close(m_fd);
        m_fd = -1;
        std::string holder = got > 0 ? std::string(buf, static_cast<std::size_t>(got)) : "?";
        while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' '))
            holder.pop_back();
        throw Error(ErrorCode::Storage, "another jamsweep process (pid " + holder +
                                            ") is running " + database.string() +
                                            "; wait for it to finish or stop it");
    }
    // "<pid> on <host>": on a cluster the holder may be another node's process.
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
    const std::string pid =
        std::to_string(::getpid()) + (host[0] ? std::string(" on ") + host : std::string()) + "\n";
    if (::ftruncate(m_fd, 0) == 0) {
        [[maybe_unused]] const ssize_t w = ::pwrite(m_fd, pid.data(), pid.size(), 0);
    }
}

ProcessLock::~ProcessLock() {
    if (m_fd >= 0) ::close(m_fd); // closing releases the flock
}

} // namespace jamsweep
