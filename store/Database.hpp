#pragma once
// A thin RAII layer over the SQLite C API, in the manner of SQLiteCpp: a connection, prepared
// statements, and a transaction that rolls back unless it is committed. Every failure throws
// jamsweep::Error(Storage) carrying SQLite's extended result code.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace jamsweep::sql {

class Statement;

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

class Statement {
public:
    Statement(sqlite3* db, const std::string& sql);
    ~Statement();
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;
    Statement(Statement&& other) noexcept;

    Statement& bind(int index, double v);
    Statement& bind(int index, std::int64_t v);
    Statement& bind(int index, int v) { return bind(index, static_cast<std::int64_t>(v)); }
    Statement& bind(int index, const std::string& v);
    Statement& bindNull(int index);
    Statement& bind(int index, std::optional<double> v) {
        return v ? bind(index, *v) : bindNull(index);
    }

    // Steps once; true while a row is available.
    bool step();
    // Steps to completion, for statements without rows.
    void run();
    void reset();

    // True when the statement cannot change the database (sqlite3_stmt_readonly); VACUUM INTO,
    // which writes another file, is not.
    bool readOnly() const;
    int columnCount() const;
    std::string columnName(int i) const;
    bool isNull(int i) const;
    int
    columnType(int i) const; // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB, SQLITE_NULL
    double getDouble(int i) const;
    std::int64_t getInt(int i) const;
    std::string getText(int i) const;
    std::string getBlob(int i) const; // the bytes, NULs included

private:
    sqlite3* m_db = nullptr;
    sqlite3_stmt* m_stmt = nullptr;
    std::string m_sql;
};

class Transaction {
public:
    // BEGIN IMMEDIATE takes the write lock at once, so a transaction never fails half-way for
    // want of it.
    explicit Transaction(Database& db);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    void commit();

private:
    Database& m_db;
    bool m_done = false;
};

} // namespace jamsweep::sql
