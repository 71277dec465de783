#include "store/Database.hpp"

#include <sqlite3.h>

#include <cctype>
#include <utility>

#include "engine/Error.hpp"

namespace jamsweep::sql {

namespace {

[[noreturn]] void fail(sqlite3* db, int rc, const std::string& context) {
    const int code = db ? sqlite3_extended_errcode(db) : rc;
    const std::string message = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    throw Error(ErrorCode::Storage,
                context + ": " + message + " (SQLite code " + std::to_string(code) + ")", code);
}

// A file: URI of the path, with every byte but the unreserved ones and '/' percent-encoded.
std::string fileUri(const std::filesystem::path& path) {
    static const char* hex = "0123456789ABCDEF";
    std::string uri = "file://"; // and the absolute path's own '/': no authority
    for (unsigned char c : std::filesystem::absolute(path).string()) {
        if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
            uri += static_cast<char>(c);
        } else {
            uri += '%';
            uri += hex[c >> 4];
            uri += hex[c & 15];
        }
    }
    return uri;
}

} // namespace

Database::Database(const std::filesystem::path& path, Mode mode) : m_path(path) {
    int flags = SQLITE_OPEN_FULLMUTEX;
    switch (mode) {
    case Mode::ReadOnly:
        flags |= SQLITE_OPEN_READONLY;
        break;
    case Mode::Immutable:
        flags |= SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
        break;
    case Mode::ReadWrite:
        flags |= SQLITE_OPEN_READWRITE;
        break;
    case Mode::ReadWriteCreate:
        flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
        break;
    }
    const std::string name =
        mode == Mode::Immutable ? fileUri(path) + "?immutable=1" : path.string();
    const int rc = sqlite3_open_v2(name.c_str(), &m_db, flags, nullptr);
    if (rc != SQLITE_OK) {
        const std::string msg = m_db ? sqlite3_errmsg(m_db) : sqlite3_errstr(rc);
        sqlite3_close(m_db);
        m_db = nullptr;
        throw Error(ErrorCode::Storage, path.string() + ": cannot open the database: " + msg, rc);
    }
    sqlite3_extended_result_codes(m_db, 1);
    sqlite3_busy_timeout(m_db, 5000);
}

Database::~Database() {
    if (m_db) sqlite3_close_v2(m_db);
}

Database::Database(Database&& other) noexcept
    : m_db(std::exchange(other.m_db, nullptr)), m_path(std::move(other.m_path)) {}

Database& Database::operator=(Database&& other) noexcept {
    if (this != &other) {
        if (m_db) sqlite3_close_v2(m_db);
        m_db = std::exchange(other.m_db, nullptr);
        m_path = std::move(other.m_path);
    }
    return *this;
}

void Database::exec(const std::string& sql) {
    char* err = nullptr;
    const int rc = sqlite3_exec(m_db, sql.c_str(), nullptr, nullptr, &err);
    if (rc != SQLITE_OK) {
        sqlite3_free(err);
        fail(m_db, rc, m_path.string());
    }
}

Statement Database::prepare(const std::string& sql) {
    return Statement(m_db, sql);
}

std::int64_t Database::queryInt(const std::string& sql) {
    Statement st(m_db, sql);
    if (!st.step()) return 0;
    return st.getInt(0);
}

std::int64_t Database::lastInsertRowid() const {
    return sqlite3_last_insert_rowid(m_db);
}
int Database::changes() const {
    return sqlite3_changes(m_db);
}

std::string Database::errorMessage() const {
    return sqlite3_errmsg(m_db);
}

Statement::Statement(sqlite3* db, const std::string& sql) : m_db(db), m_sql(sql) {
    const char* tail = nullptr;
    const int rc =
        sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &m_stmt, &tail);
    if (rc != SQLITE_OK)
        fail(db, rc, sqlite3_db_filename(db, "main") ? sqlite3_db_filename(db, "main") : "sqlite");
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
    if (rc != SQLITE_OK) fail(m_db, rc, "bind");
    return *this;
}

Statement& Statement::bind(int index, std::int64_t v) {
    const int rc = sqlite3_bind_int64(m_stmt, index, v);
    if (rc != SQLITE_OK) fail(m_db, rc, "bind");
    return *this;
}

Statement& Statement::bind(int index, const std::string& v) {
    const int rc =
        sqlite3_bind_text(m_stmt, index, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    if (rc != SQLITE_OK) fail(m_db, rc, "bind");
    return *this;
}

Statement& Statement::bindNull(int index) {
    const int rc = sqlite3_bind_null(m_stmt, index);
    if (rc != SQLITE_OK) fail(m_db, rc, "bind");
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
        fail(m_db, rc, where + "the database is damaged");
    fail(m_db, rc, where + "executing '" + m_sql.substr(0, 60) + "'");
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

Transaction::Transaction(Database& db) : m_db(db) {
    m_db.exec("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
    if (!m_done) {
        try {
            m_db.exec("ROLLBACK");
        } catch (...) {
            // a destructor must not throw; SQLite rolls back by itself when the connection closes
        }
    }
}

void Transaction::commit() {
    m_db.exec("COMMIT");
    m_done = true;
}

} // namespace jamsweep::sql
