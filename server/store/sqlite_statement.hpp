#pragma once
// RAII prepared statement. Binding indices are 1-based as in SQLite.
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/core/result.hpp"

namespace strider::store {

struct Ok {};
using Status = Result<Ok>;

class SqliteStatement {
 public:
  SqliteStatement() = default;
  SqliteStatement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  SqliteStatement(SqliteStatement&& o) noexcept : db_(o.db_), stmt_(o.stmt_) { o.stmt_ = nullptr; }
  SqliteStatement& operator=(SqliteStatement&& o) noexcept;
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;
  ~SqliteStatement();

  SqliteStatement& bind(int i, std::int64_t v);
  SqliteStatement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  SqliteStatement& bind(int i, double v);
  SqliteStatement& bind(int i, std::string_view v);  // copied (SQLITE_TRANSIENT)
  SqliteStatement& bind_blob(int i, std::span<const std::uint8_t> v);
  SqliteStatement& bind_null(int i);
  SqliteStatement& bind(int i, std::optional<double> v) { return v ? bind(i, *v) : bind_null(i); }
  SqliteStatement& bind(int i, std::optional<std::int64_t> v) { return v ? bind(i, *v) : bind_null(i); }

  // true: a row is available; false: done. Errors carry SQLite's message.
  Result<bool> step();
  // Runs to completion (for statements without rows).
  Status run();
  void reset();  // also clears bindings

  bool is_null(int col) const;
  std::int64_t column_int64(int col) const;
  double column_double(int col) const;
  std::optional<double> column_optional_double(int col) const;
  std::string column_text(int col) const;
  std::vector<std::uint8_t> column_blob(int col) const;

  sqlite3_stmt* handle() const { return stmt_; }

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace strider::store
