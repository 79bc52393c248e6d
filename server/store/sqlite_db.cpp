#include "server/store/sqlite_db.hpp"

#include <utility>

namespace strider::store {

Result<SqliteDb> SqliteDb::open(const std::string& path, bool create, Durability durability, bool read_only_queries) {
  sqlite3* raw = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc);
    if (raw) sqlite3_close(raw);
    return Result<SqliteDb>::failure(Diagnostic{path, 0, "", "", "cannot open database: " + msg});
  }
  SqliteDb db(raw, path);
  sqlite3_busy_timeout(raw, 10000);
  sqlite3_extended_result_codes(raw, 1);
  std::string pragmas = "PRAGMA foreign_keys = ON;";
  if (!read_only_queries) {
    pragmas += "PRAGMA journal_mode = WAL;";
    pragmas += durability == Durability::full ? "PRAGMA synchronous = FULL;" : "PRAGMA synchronous = NORMAL;";
  } else {
    pragmas += "PRAGMA query_only = ON;";
  }
  if (Status s = db.exec(pragmas); !s.ok()) return s.errors();
  if (!read_only_queries) {
    // journal_mode answers with the mode it got; anything but wal (e.g. on a
    // file system without shared memory) would break the reader/writer split.
    auto st = db.prepare("PRAGMA journal_mode");
    if (!st.ok()) return st.errors();
    auto row = st.value().step();
    if (!row.ok()) return row.errors();
    if (st.value().column_text(0) != "wal")
      return Result<SqliteDb>::failure(
          Diagnostic{path, 0, "", "", "WAL mode unavailable (journal_mode is '" + st.value().column_text(0) + "')"});
  }
  return db;
}

SqliteDb::SqliteDb(SqliteDb&& o) noexcept
    : db_(std::exchange(o.db_, nullptr)), path_(std::move(o.path_)), cache_(std::move(o.cache_)) {}

SqliteDb& SqliteDb::operator=(SqliteDb&& o) noexcept {
  if (this != &o) {
    close();
    db_ = std::exchange(o.db_, nullptr);
    path_ = std::move(o.path_);
    cache_ = std::move(o.cache_);
  }
  return *this;
}

SqliteDb::~SqliteDb() { close(); }

void SqliteDb::close() {
  cache_.clear();  // statements first
  if (db_) sqlite3_close(db_);
  db_ = nullptr;
}

Diagnostic SqliteDb::error(std::string_view what) const {
  return Diagnostic{path_, 0, "", "", std::string(what) + ": " + sqlite3_errmsg(db_)};
}

Status SqliteDb::exec(std::string_view sql) {
  char* err = nullptr;
  const std::string text(sql);
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    return Status::failure(Diagnostic{path_, 0, "", "", msg});
  }
  return Ok{};
}

Result<SqliteStatement> SqliteDb::prepare(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr) != SQLITE_OK)
    return Result<SqliteStatement>::failure(error("cannot prepare '" + std::string(sql.substr(0, 60)) + "'"));
  return SqliteStatement(db_, stmt);
}

void SqliteDb::reset_cached() {
  for (auto& [sql, st] : cache_) st->reset();
}

Result<SqliteStatement*> SqliteDb::cached(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end()) {
    auto st = prepare(sql);
    if (!st.ok()) return st.errors();
    it = cache_.emplace(sql, std::make_unique<SqliteStatement>(std::move(st).value())).first;
  } else {
    it->second->reset();
  }
  return it->second.get();
}

}  // namespace strider::store
