#include "store/Statement.hpp"

#include <sqlite3.h>

#include <utility>

#include "store/SqliteFailure.hpp"

namespace jamsweep::sql {

Statement::Statement(sqlite3* db, const std::string& sql) : m_db(db), m_sql(sql) {
    const char* tail = nullptr;
    const int rc =
        sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &m_stmt, &tail);
    if (rc != SQLITE_OK)
        throwSqliteFailure(
            db, rc, sqlite3_db_filename(db, "main") ? sqlite3_db_filename(db, "main") : "sqlite");
    // A statement is one statement: silently ignoring the rest would surprise.
    if (!m_stmt) throw Error(ErrorCode::InvalidInput, "empty SQL statement");
    for (const char* c = tail; c && *c; ++c)
        if (*c != ' ' && *c != '\t' && *c != '\n' && *c != '\r' && *c != ';') {
            sqlite3_finalize(m_stmt);
            m_stmt = nullptr;
            throw Error(ErrorCode::InvalidInput, "one SQL statement at a time, not '" + sql + "'");
        }
}

Statement::~Statement() {
    if (m_stmt) sqlite3_finalize(m_stmt);
}

Statement::Statement(Statement&& other) noexcept
    : m_db(other.m_db), m_stmt(std::exchange(other.m_stmt, nullptr)),
      m_sql(std::move(other.m_sql)) {}

Statement& Statement::bind(int index, double v) {
    const int rc = sqlite3_bind_double(m_stmt, index, v);
    if (rc != SQLITE_OK) throwSqliteFailure(m_db, rc, "bind");
    return *this;
}

Statement& Statement::bind(int index, std::int64_t v) {
    const int rc = sqlite3_bind_int64(m_stmt, index, v);
    if (rc != SQLITE_OK) throwSqliteFailure(m_db, rc, "bind");
    return *this;
}

Statement& Statement::bind(int index, const std::string& v) {
    const int rc =
        sqlite3_bind_text(m_stmt, index, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    if (rc != SQLITE_OK) throwSqliteFailure(m_db, rc, "bind");
    return *this;
}

Statement& Statement::bindNull(int index) {
    const int rc = sqlite3_bind_null(m_stmt, index);
    if (rc != SQLITE_OK) throwSqliteFailure(m_db, rc, "bind");
    return *this;
}

bool Statement::step() {
    const int rc = sqlite3_step(m_stmt);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    // Named after the file: a command reads several databases. A damaged page shows only when a
    // statement reaches it, long after the open checked the header.
    const char* file = sqlite3_db_filename(m_db, "main");
    const std::string where = file && *file ? std::string(file) + ": " : std::string();
    const int primary = sqlite3_extended_errcode(m_db) & 0xff;
    if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB)
        throwSqliteFailure(m_db, rc, where + "the database is damaged");
    throwSqliteFailure(m_db, rc, where + "executing '" + m_sql.substr(0, 60) + "'");
}

void Statement::run() {
    while (step()) {
    }
    reset();
}

void Statement::reset() {
    sqlite3_reset(m_stmt);
    sqlite3_clear_bindings(m_stmt);
}

bool Statement::readOnly() const {
    return sqlite3_stmt_readonly(m_stmt) != 0;
}
int Statement::columnCount() const {
    return sqlite3_column_count(m_stmt);
}
std::string Statement::columnName(int i) const {
    return sqlite3_column_name(m_stmt, i);
}
bool Statement::isNull(int i) const {
    return sqlite3_column_type(m_stmt, i) == SQLITE_NULL;
}
int Statement::columnType(int i) const {
    return sqlite3_column_type(m_stmt, i);
}
double Statement::getDouble(int i) const {
    return sqlite3_column_double(m_stmt, i);
}
std::int64_t Statement::getInt(int i) const {
    return sqlite3_column_int64(m_stmt, i);
}
std::string Statement::getText(int i) const {
    const auto* p = sqlite3_column_text(m_stmt, i);
    return p ? std::string(reinterpret_cast<const char*>(p)) : std::string();
}
std::string Statement::getBlob(int i) const {
    const void* p = sqlite3_column_blob(m_stmt, i);
    const int n = sqlite3_column_bytes(m_stmt, i);
    return p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(n))
             : std::string();
}

} // namespace jamsweep::sql
