#pragma once
// The directory of a database's run files, <dir>/<stem>.runs, and the claim on it. Two databases
// of one stem (a.sqlite and a.db) would share that directory, and with it the run file of a task
// both hold (its name is the task's hash): two campaigns could then write one HDF5 file at once.
// So whatever writes run files first claims the directory for its database: a stamp file in it,
// ".database", names the database it belongs to, and another database of the same stem is
// refused while that one exists.
#include <filesystem>

namespace jamsweep {

// <dir>/<stem>.runs for <dir>/<stem>.<ext>.
std::filesystem::path runsDirectoryOf(const std::filesystem::path& database);

// Creates the runs directory if need be and claims it for the database: writes the stamp if there
// is none (atomically: of two processes claiming at once, one writes it and the other reads it),
// keeps it if it names this database (or a name for the same file), and takes it over if the
// database it names is gone (renamed, or deleted). Throws Error(Storage) when it names another
// database that exists, or when the directory or stamp cannot be written or read. Creates nothing
// but the directory and the stamp.
void claimRunsDirectory(const std::filesystem::path& database);

// The stamp's path: <runs directory>/.database.
std::filesystem::path runsDirectoryStamp(const std::filesystem::path& database);

} // namespace jamsweep
