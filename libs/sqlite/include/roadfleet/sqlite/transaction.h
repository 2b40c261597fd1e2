#pragma once
// BEGIN IMMEDIATE ... COMMIT on one Database (RAII): rolled back unless commit() returned.
// IMMEDIATE takes the write lock at the start, so a transaction that reads, then writes,
// cannot fail half-way on another connection's lock (the busy timeout applies at BEGIN).
#include "roadfleet/sqlite/database.h"

namespace roadfleet::sqlite {

class Transaction {
 public:
  explicit Transaction(Database& db);
  /// Rolls back when not committed (errors of the rollback are ignored).
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;

  /// Throws Error when the commit fails (the destructor then rolls back).
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace roadfleet::sqlite
