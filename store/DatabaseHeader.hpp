#pragma once
// The first 100 bytes of an SQLite file, read without SQLite: a reader's SQLite connection to a
// WAL database makes -wal and -shm files beside it, and a read-only connection leaves them there,
// so a file the store refuses anyway (another program's, a newer schema) is refused from its
// header before SQLite touches it. https://www.sqlite.org/fileformat.html#the_database_header
#include <cstdint>
#include <filesystem>
#include <optional>

namespace jamsweep {

struct DatabaseHeader {
    bool sqlite = false;              // "SQLite format 3\0" at offset 0
    bool wal = false;                 // file format read/write versions 2 (offsets 18, 19)
    std::uint32_t user_version = 0;   // offset 60, big-endian: jamsweep's schema version
    std::uint32_t application_id = 0; // offset 68, big-endian
};

// The header, or nothing when the file cannot be read or is shorter than a header (an empty
// file, or one SQLite has not written yet).
std::optional<DatabaseHeader> readDatabaseHeader(const std::filesystem::path& path);

} // namespace jamsweep
