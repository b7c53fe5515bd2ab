// RAII over the SQLite3 C API (see sqlite_connection.hpp).
#include "sqlite_connection.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <cctype>

namespace isopart {

namespace {

// A file: URI for `path` (RFC 3986 percent-encoding of everything but unreserved
// characters and '/'), so that names with '?', '#' or '%' stay names.
std::string file_uri(const std::string& path, std::string_view query) {
  // An absolute path after an empty authority ("file:///..."), a relative one directly.
  std::string uri = path.starts_with('/') ? "file://" : "file:";
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~')
      uri += static_cast<char>(c);
    else
      uri += fmt::format("%{:02X}", c);
  }
  if (!query.empty()) uri += fmt::format("?{}", query);
  return uri;
}

}  // namespace

SqliteConnection::SqliteConnection(const std::string& path, int flags, OpenMode mode)
    : path_(path) {
  const std::string name =
      mode == OpenMode::immutable ? file_uri(path, "immutable=1") : file_uri(path, "");
  const int result = sqlite3_open_v2(name.c_str(), &db_, flags | SQLITE_OPEN_URI, nullptr);
  if (result != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(result);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(fmt::format("{}: cannot open database: {}", path, message));
  }
  sqlite3_extended_result_codes(db_, 1);
  // Before any statement: every lock wait, the first one included, waits this long.
  sqlite3_busy_timeout(db_, busy_timeout_milliseconds);
}

SqliteConnection::~SqliteConnection() {
  sqlite3_close_v2(db_);
}

void SqliteConnection::fail(std::string_view what) const {
  throw StoreError(fmt::format("{}: {}: {}", path_, what, sqlite3_errmsg(db_)));
}

void SqliteConnection::execute(std::string_view sql) {
  char* message = nullptr;
  const std::string text(sql);
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string reason = message ? message : sqlite3_errmsg(db_);
    sqlite3_free(message);
    throw StoreError(fmt::format("{}: {}", path_, reason));
  }
}

std::int64_t SqliteConnection::query_integer(std::string_view sql) {
  SqliteStatement statement(*this, sql);
  return statement.step() ? statement.column_integer(0) : 0;
}

std::string SqliteConnection::query_text(std::string_view sql) {
  SqliteStatement statement(*this, sql);
  return statement.step() ? statement.column_text(0) : std::string();
}

int SqliteConnection::changes() const {
  return sqlite3_changes(db_);
}

SqliteStatement::SqliteStatement(SqliteConnection& connection, std::string_view sql)
    : connection_(connection) {
  if (sqlite3_prepare_v3(connection.handle(), sql.data(), static_cast<int>(sql.size()),
                         SQLITE_PREPARE_PERSISTENT, &statement_, nullptr) != SQLITE_OK)
    connection.fail("cannot read the database (missing or damaged tables)");
}

SqliteStatement::~SqliteStatement() {
  sqlite3_finalize(statement_);
}

SqliteStatement& SqliteStatement::bind(std::int64_t value) {
  if (sqlite3_bind_int64(statement_, next_parameter_++, value) != SQLITE_OK)
    connection_.fail("bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(double value) {
  if (sqlite3_bind_double(statement_, next_parameter_++, value) != SQLITE_OK)
    connection_.fail("bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(std::string_view text) {
  if (sqlite3_bind_text64(statement_, next_parameter_++, text.data(), text.size(), SQLITE_TRANSIENT,
                          SQLITE_UTF8) != SQLITE_OK)
    connection_.fail("bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind_blob(std::span<const std::byte> bytes) {
  // A null pointer would bind NULL; an empty array is a zero-length BLOB.
  const int result = bytes.empty()
                         ? sqlite3_bind_zeroblob(statement_, next_parameter_++, 0)
                         : sqlite3_bind_blob64(statement_, next_parameter_++, bytes.data(),
                                               bytes.size(), SQLITE_TRANSIENT);
  if (result != SQLITE_OK) connection_.fail("bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind_null() {
  if (sqlite3_bind_null(statement_, next_parameter_++) != SQLITE_OK) connection_.fail("bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind_text_or_null(std::string_view text) {
  return text.empty() ? bind_null() : bind(text);
}

bool SqliteStatement::step() {
  const int result = sqlite3_step(statement_);
  if (result == SQLITE_ROW) return true;
  if (result == SQLITE_DONE) return false;
  connection_.fail("database error");
}

void SqliteStatement::run() {
  while (step()) {
  }
}

void SqliteStatement::reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
  next_parameter_ = 1;
}

std::int64_t SqliteStatement::column_integer(int column) const {
  return sqlite3_column_int64(statement_, column);
}

double SqliteStatement::column_double(int column) const {
  return sqlite3_column_double(statement_, column);
}

std::string SqliteStatement::column_text(int column) const {
  const auto* text = sqlite3_column_text(statement_, column);
  if (!text) return {};
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)));
}

std::span<const std::byte> SqliteStatement::column_blob(int column) const {
  const void* data = sqlite3_column_blob(statement_, column);
  const int size = sqlite3_column_bytes(statement_, column);
  if (!data || size == 0) return {};
  return {static_cast<const std::byte*>(data), static_cast<std::size_t>(size)};
}

bool SqliteStatement::column_is_null(int column) const {
  return sqlite3_column_type(statement_, column) == SQLITE_NULL;
}

SqliteTransaction::SqliteTransaction(SqliteConnection& connection) : connection_(connection) {
  connection_.execute("BEGIN IMMEDIATE");
}

SqliteTransaction::~SqliteTransaction() {
  if (open_) sqlite3_exec(connection_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void SqliteTransaction::commit() {
  connection_.execute("COMMIT");
  open_ = false;
}

}  // namespace isopart
