#include "store/RunsDirectory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <system_error>

#include "engine/Error.hpp"
#include "store/ProcessLock.hpp"

namespace jamsweep {

namespace {

[[noreturn]] void storageError(const std::string& message) {
    throw Error(ErrorCode::Storage, message);
}

// The path a stamp holds for a database: absolute, symlinks resolved where they exist.
std::filesystem::path stampedPath(const std::filesystem::path& database) {
    std::error_code ec;
    std::filesystem::path p = std::filesystem::weakly_canonical(database, ec);
    if (ec) p = std::filesystem::absolute(database, ec);
    if (ec) storageError(database.string() + ": cannot resolve the path (" + ec.message() + ")");
    return p;
}

bool existsOrThrow(const std::filesystem::path& p) {
    std::error_code ec;
    const bool there = std::filesystem::exists(p, ec);
    if (ec) storageError(p.string() + ": cannot tell whether it exists (" + ec.message() + ")");
    return there;
}

// Whether two paths name one file or directory (false when either does not exist).
bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b) {
    std::error_code ec;
    return std::filesystem::equivalent(a, b, ec) && !ec;
}

// The stamp's database, if it has one that is alive and still uses this directory: the database
// that keeps another one out.
std::optional<std::filesystem::path> liveOwner(const std::filesystem::path& database) {
    const std::filesystem::path stamp = runsDirectoryStamp(database);
    if (!existsOrThrow(stamp)) return std::nullopt;
    std::ifstream in(stamp);
    if (!in) storageError(stamp.string() + ": cannot read (" + std::strerror(errno) + ")");
    std::string line;
    std::getline(in, line);
    if (line.empty()) return std::nullopt;
    std::filesystem::path owner(line);
    if (owner.is_relative()) owner = database.parent_path() / owner; // a stamp of 2026-12-16
    if (owner == stampedPath(database) || sameFile(owner, database))
        return std::nullopt;                                                       // this one
    if (!existsOrThrow(owner) && !ProcessLock::isHeld(owner)) return std::nullopt; // gone
    // A copy of the directory brings its stamp along; the original database uses its own.
    if (!sameFile(runsDirectoryOf(owner), runsDirectoryOf(database))) return std::nullopt;
    return owner;
}

[[noreturn]] void refuse(const std::filesystem::path& database,
                         const std::filesystem::path& owner) {
    storageError(runsDirectoryOf(database).string() + " holds the run files of " + owner.string() +
                 ", and " + database.string() +
                 " would write its own there too: rename one of the two databases, with its "
                 ".runs directory");
}

// An flock on the directory itself, for the life of the object.
class DirectoryLock {
public:
    explicit DirectoryLock(const std::filesystem::path& dir)
        : m_fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
        if (m_fd < 0 || ::flock(m_fd, LOCK_EX) != 0) {
            const std::string why = std::strerror(errno);
            if (m_fd >= 0) ::close(m_fd);
            storageError(dir.string() + ": cannot lock the run files' directory (" + why + ")");
        }
    }
    ~DirectoryLock() { ::close(m_fd); }
    DirectoryLock(const DirectoryLock&) = delete;
    DirectoryLock& operator=(const DirectoryLock&) = delete;

private:
    int m_fd;
};

// Writes the stamp whole or not at all: a temporary of this process's, renamed over it.
void writeStamp(const std::filesystem::path& stamp, const std::filesystem::path& database) {
    const std::filesystem::path tmp =
        stamp.string() + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
    std::error_code ec;
    {
        std::ofstream out(tmp, std::ios::trunc);
        out << database.string() << '\n';
        out.close();
        if (!out) {
            std::filesystem::remove(tmp, ec);
            storageError(stamp.string() + ": cannot write");
        }
    }
    std::filesystem::rename(tmp, stamp, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        storageError(stamp.string() + ": cannot write (" + ec.message() + ")");
    }
}

} // namespace

std::filesystem::path runsDirectoryOf(const std::filesystem::path& database) {
    return database.parent_path() / (database.stem().string() + ".runs");
}

std::filesystem::path runsDirectoryStamp(const std::filesystem::path& database) {
    return runsDirectoryOf(database) / ".database";
}

void checkRunsDirectories(const std::vector<std::filesystem::path>& databases) {
    for (std::size_t i = 0; i < databases.size(); ++i) {
        if (const auto owner = liveOwner(databases[i])) refuse(databases[i], *owner);
        for (std::size_t j = 0; j < i; ++j) {
            const std::filesystem::path a = stampedPath(databases[j]);
            const std::filesystem::path b = stampedPath(databases[i]);
            if (a == b || sameFile(databases[i], databases[j])) continue; // one database
            const std::filesystem::path ra = runsDirectoryOf(a), rb = runsDirectoryOf(b);
            if (ra == rb || sameFile(ra, rb))
                storageError(databases[j].string() + " and " + databases[i].string() +
                             " would share the run files' directory " + rb.string() +
                             ": rename one of them");
        }
    }
}

void claimRunsDirectory(const std::filesystem::path& database) {
    const std::filesystem::path dir = runsDirectoryOf(database);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec)
        storageError(dir.string() + ": cannot create the run files' directory (" + ec.message() +
                     ")");
    const DirectoryLock lock(dir);
    if (const auto owner = liveOwner(database)) refuse(database, *owner);
    const std::filesystem::path stamp = runsDirectoryStamp(database);
    const std::filesystem::path self = stampedPath(database);
    if (existsOrThrow(stamp)) {
        std::ifstream in(stamp);
        std::string line;
        std::getline(in, line);
        std::filesystem::path named(line);
        if (named.is_relative()) named = database.parent_path() / named;
        // already this database's (a relative stamp, of 2026-12-16, is written again absolute)
        if (!std::filesystem::path(line).is_relative() &&
            (named == self || sameFile(named, database)))
            return;
    }
    writeStamp(stamp, self);
}

} // namespace jamsweep
