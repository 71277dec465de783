#include "store/RunsDirectory.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "engine/Error.hpp"

namespace jamsweep {

namespace {

[[noreturn]] void storageError(const std::string& message) {
    throw Error(ErrorCode::Storage, message);
}

std::string readStamp(const std::filesystem::path& stamp) {
    std::ifstream in(stamp);
    if (!in) storageError(stamp.string() + ": cannot read (" + std::strerror(errno) + ")");
    std::string name;
    std::getline(in, name);
    return name;
}

// Writes the stamp whole or not at all: a temporary beside it, renamed over it.
void replaceStamp(const std::filesystem::path& stamp, const std::string& name) {
    const std::filesystem::path tmp = stamp.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::trunc);
        out << name << '\n';
        out.close();
        if (!out) storageError(tmp.string() + ": cannot write");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, stamp, ec);
    if (ec) storageError(stamp.string() + ": cannot write (" + ec.message() + ")");
}

} // namespace

std::filesystem::path runsDirectoryOf(const std::filesystem::path& database) {
    return database.parent_path() / (database.stem().string() + ".runs");
}

std::filesystem::path runsDirectoryStamp(const std::filesystem::path& database) {
    return runsDirectoryOf(database) / ".database";
}

void claimRunsDirectory(const std::filesystem::path& database) {
    const std::filesystem::path dir = runsDirectoryOf(database);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec)
        storageError(dir.string() + ": cannot create the run files' directory (" + ec.message() +
                     ")");
    const std::filesystem::path stamp = runsDirectoryStamp(database);
    const std::string name = database.filename().string();
    const int fd = ::open(stamp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
        const std::string line = name + "\n";
        const bool written =
            ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
        const bool closed = ::close(fd) == 0;
        if (!written || !closed) {
            std::filesystem::remove(stamp, ec); // a torn stamp would refuse this very database
            storageError(stamp.string() + ": cannot write");
        }
        return;
    }
    if (errno != EEXIST)
        storageError(stamp.string() + ": cannot create (" + std::strerror(errno) + ")");
    const std::string owner = readStamp(stamp);
    if (owner == name) return;
    const std::filesystem::path other = database.parent_path() / owner;
    const bool other_exists = !owner.empty() && std::filesystem::exists(other, ec);
    if (other_exists && !std::filesystem::equivalent(other, database, ec))
        storageError(dir.string() + " holds the run files of " + other.string() + ", and " +
                     database.string() +
                     " (the same stem) would share them: rename one of the two databases, with "
                     "its .runs directory");
    replaceStamp(stamp, name); // its database is gone (renamed or deleted), or is this one
}

} // namespace jamsweep
