#pragma once
// RAII SQLite connection with a cache of prepared statements (the writer and
// readers run the same few statements millions of times). Not thread-safe:
// one connection per thread (SQLite itself is built serialised, but sharing
// a connection would serialise readers behind the writer anyway).
#include <sqlite3.h>

#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "common/core/result.hpp"
#include "server/store/sqlite_statement.hpp"

namespace strider::store {

enum class Durability {
  // WAL fsync'd at every COMMIT: a committed transaction survives power loss.
  full,
  // WAL fsync'd only at checkpoints: survives a process kill, not power loss.
  normal,
};

class SqliteDb {
 public:
  // Opens (creating if asked) and sets WAL mode, the durability level,
  // foreign keys on and a busy timeout.
  static Result<SqliteDb> open(const std::string& path, bool create, Durability durability, bool read_only_queries);

  SqliteDb(SqliteDb&& o) noexcept;
  SqliteDb& operator=(SqliteDb&& o) noexcept;
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;
  ~SqliteDb();

  // Runs one or more statements without parameters.
  Status exec(std::string_view sql);
  // A cached statement, reset and ready to bind. The reference stays valid
  // until the connection closes; do not hold it across another cached() of
  // the same SQL text.
  Result<SqliteStatement*> cached(const std::string& sql);
  Result<SqliteStatement> prepare(std::string_view sql);
  // Resets every cached statement: a statement left mid-result would keep
  // its read snapshot (and block checkpoints) indefinitely.
  void reset_cached();
  std::int64_t last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }
  int changes() const { return sqlite3_changes(db_); }
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }
  Diagnostic error(std::string_view what) const;

 private:
  SqliteDb(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  void close();
  sqlite3* db_ = nullptr;
  std::string path_;
  std::map<std::string, std::unique_ptr<SqliteStatement>, std::less<>> cache_;
};

}  // namespace strider::store
