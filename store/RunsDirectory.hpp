#pragma once
// The directory of a database's run files, <dir>/<stem>.runs, and the claim on it. Two databases
// of one stem (a.sqlite and a.db) would share that directory, and with it the run file of a task
// both hold (its name is the task's hash): two campaigns could then write one HDF5 file at once.
// The same goes for two databases whose .runs directories are links to one scratch directory. So
// whatever writes run files first claims the directory for its database: a stamp file in it,
// ".database", holds the database's absolute path, and another database is refused while the one
// named is alive (its file exists, or a process holds its lock) and still has this directory.
#include <filesystem>
#include <vector>

namespace jamsweep {

// <dir>/<stem>.runs for <dir>/<stem>.<ext>.
std::filesystem::path runsDirectoryOf(const std::filesystem::path& database);

// The stamp's path: <runs directory>/.database.
std::filesystem::path runsDirectoryStamp(const std::filesystem::path& database);

// Without writing anything: throws Error(Storage) if a claim of any of these databases would be
// refused, or if two of them (different files) would share one directory. Run it before taking
// any lock, so that a refusal leaves nothing behind.
void checkRunsDirectories(const std::vector<std::filesystem::path>& databases);

// Creates the runs directory if need be and claims it for the database, under an flock on the
// directory (claims of one directory are serialised): writes the stamp (whole: a temporary
// renamed over it) if there is none, or if the database it names is gone (renamed or deleted, and
// no process holds its lock) or no longer uses this directory (the stamp came with a copy of the
// directory); keeps it if it names this database (or another name of the same file). Throws
// Error(Storage) when it names another live database of this directory, or when the directory or
// stamp cannot be written or read. Creates nothing but the directory and the stamp.
void claimRunsDirectory(const std::filesystem::path& database);

} // namespace jamsweep
