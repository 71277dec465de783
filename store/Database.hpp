#pragma once
// A connection to an SQLite database: a thin RAII layer over the C API, in the manner of
// SQLiteCpp, with its prepared statements (store/Statement.hpp) and transactions
// (store/Transaction.hpp). Every failure throws jamsweep::Error(Storage) carrying SQLite's
// extended result code.
#include <cstdint>
#include <filesystem>
#include <string>

#include "store/Statement.hpp"

struct sqlite3;

namespace jamsweep::sql {

class Database {
public:
    // Immutable: read-only, and SQLite told that the file cannot change (the URI parameter
    // immutable=1), so it takes no locks and needs no -shm file beside it. Only for a file in a
    // directory this process cannot write, where no WAL file can be made either.
    enum class Mode { ReadOnly, Immutable, ReadWrite, ReadWriteCreate };

    Database(const std::filesystem::path& path, Mode mode);
    ~Database();
    Database(const Database&) = delete;
    Database& operator=(const Database&) = delete;
    Database(Database&& other) noexcept;
    Database& operator=(Database&& other) noexcept;

    void exec(const std::string& sql);
    Statement prepare(const std::string& sql);
    // First column of the first row as an integer (PRAGMAs, counts).
    std::int64_t queryInt(const std::string& sql);
    std::int64_t lastInsertRowid() const;
    int changes() const;
    // SQLite's message for the last call that failed (a statement that did not prepare, say).
    std::string errorMessage() const;
    const std::filesystem::path& path() const noexcept { return m_path; }
    sqlite3* handle() const noexcept { return m_db; }

private:
    sqlite3* m_db = nullptr;
    std::filesystem::path m_path;
};

} // namespace jamsweep::sql
