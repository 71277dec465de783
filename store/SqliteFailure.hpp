#pragma once
// How the store's SQLite wrappers fail (internal to store/): Error(Storage) with the context,
// SQLite's message and its extended result code.
#include <sqlite3.h>

#include <string>

#include "engine/Error.hpp"

namespace jamsweep::sql {

[[noreturn]] inline void throwSqliteFailure(sqlite3* db, int rc, const std::string& context) {
    const int code = db ? sqlite3_extended_errcode(db) : rc;
    const std::string message = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    throw Error(ErrorCode::Storage,
                context + ": " + message + " (SQLite code " + std::to_string(code) + ")", code);
}

} // namespace jamsweep::sql
