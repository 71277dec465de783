#pragma once
// A transaction that rolls back unless it is committed (RAII, as SQLiteCpp's).
#include "store/Database.hpp"

namespace jamsweep::sql {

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
