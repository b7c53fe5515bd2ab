// A tiny RAII layer over the SQLite3 C API: a connection, prepared statements with
// sequential binding, and transactions that roll back unless committed. Errors throw
// StoreError naming the database.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "store_error.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace isopart {

// How long a statement waits for another connection's lock before failing.
constexpr int busy_timeout_milliseconds = 10000;

class SqliteConnection {
 public:
  // `immutable`: the file is read as it is, without locks or a WAL (for a database in a
  // folder where SQLite cannot create its -shm file; nobody may write it meanwhile).
  enum class OpenMode { normal, immutable };
  // flags: SQLITE_OPEN_* (read-write, create, ...). The busy timeout is set before any
  // statement runs.
  SqliteConnection(const std::string& path, int flags, OpenMode mode = OpenMode::normal);
  ~SqliteConnection();
  SqliteConnection(const SqliteConnection&) = delete;
  SqliteConnection& operator=(const SqliteConnection&) = delete;

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

  // Runs one or more statements that return no rows of interest.
  void execute(std::string_view sql);
  // Runs a statement returning one integer (e.g. a PRAGMA); 0 when it returns no row.
  std::int64_t query_integer(std::string_view sql);
  std::string query_text(std::string_view sql);
  // Rows changed by the last INSERT, UPDATE or DELETE.
  int changes() const;

  [[noreturn]] void fail(std::string_view what) const;  // adds SQLite's message

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

class SqliteStatement {
 public:
  SqliteStatement(SqliteConnection& connection, std::string_view sql);
  ~SqliteStatement();
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  // Binds the next parameter (1, 2, 3, ... since the last reset).
  SqliteStatement& bind(std::int64_t value);
  SqliteStatement& bind(int value) { return bind(static_cast<std::int64_t>(value)); }
  SqliteStatement& bind(double value);
  SqliteStatement& bind(std::string_view text);
  SqliteStatement& bind_blob(std::span<const std::byte> bytes);
  SqliteStatement& bind_null();
  // NULL for an empty string.
  SqliteStatement& bind_text_or_null(std::string_view text);

  // True when a row is ready; false when done. Throws on error.
  bool step();
  // Steps a statement that returns no rows.
  void run();
  // Back to the start, bindings cleared.
  void reset();

  std::int64_t column_integer(int column) const;
  double column_double(int column) const;
  std::string column_text(int column) const;  // "" for NULL
  std::span<const std::byte> column_blob(int column) const;
  bool column_is_null(int column) const;

 private:
  SqliteConnection& connection_;
  sqlite3_stmt* statement_ = nullptr;
  int next_parameter_ = 1;
};

// Resets a statement when leaving scope, so that no statement stays active after an
// exception or an early return.
class StatementUse {
 public:
  explicit StatementUse(SqliteStatement& statement) : statement_(statement) { statement_.reset(); }
  ~StatementUse() { statement_.reset(); }
  StatementUse(const StatementUse&) = delete;
  StatementUse& operator=(const StatementUse&) = delete;
  SqliteStatement* operator->() { return &statement_; }
  SqliteStatement& operator*() { return statement_; }

 private:
  SqliteStatement& statement_;
};

// BEGIN IMMEDIATE on construction (takes the write lock up front, so a busy database
// waits in BEGIN rather than failing at COMMIT); ROLLBACK on destruction unless
// commit() ran.
class SqliteTransaction {
 public:
  explicit SqliteTransaction(SqliteConnection& connection);
  ~SqliteTransaction();
  SqliteTransaction(const SqliteTransaction&) = delete;
  SqliteTransaction& operator=(const SqliteTransaction&) = delete;
  void commit();

 private:
  SqliteConnection& connection_;
  bool open_ = true;
};

}  // namespace isopart
