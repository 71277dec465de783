#pragma once
// A prepared SQLite statement (RAII: finalized when it goes), its bindings and its columns. A
// failure throws jamsweep::Error(Storage) with SQLite's extended result code.
#include <cstdint>
#include <optional>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace jamsweep::sql {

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

} // namespace jamsweep::sql
