#include "server/store/migrations.hpp"

#include <string>

namespace strider::store {
namespace {

constexpr Migration kMigrations[] = {
#include "migrations_sql.inc"
};

constexpr std::string_view kVersionTable =
    "CREATE TABLE IF NOT EXISTS schema_version ("
    " version INTEGER PRIMARY KEY, name TEXT NOT NULL, applied_ms INTEGER NOT NULL)";

}  // namespace

std::span<const Migration> migrations() { return kMigrations; }

Result<int> schema_version(SqliteDb& db) {
  auto exists = db.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'schema_version'");
  if (!exists.ok()) return exists.errors();
  if (auto r = exists.value().step(); !r.ok()) return r.errors();
  if (exists.value().column_int64(0) == 0) return 0;
  auto st = db.prepare("SELECT coalesce(max(version), 0) FROM schema_version");
  if (!st.ok()) return st.errors();
  if (auto r = st.value().step(); !r.ok()) return r.errors();
  return static_cast<int>(st.value().column_int64(0));
}

Result<int> apply_migrations(SqliteDb& db, std::int64_t now_ms) {
  if (Status s = db.exec(kVersionTable); !s.ok()) return s.errors();
  Result<int> current = schema_version(db);
  if (!current.ok()) return current.errors();
  const int latest = migrations().empty() ? 0 : migrations().back().version;
  if (current.value() > latest)
    return Result<int>::failure(Diagnostic{db.path(), 0, "", "", "database schema version " + std::to_string(current.value()) +
                                                                     " is newer than this build (knows up to " +
                                                                     std::to_string(latest) + ")"});
  for (const Migration& m : migrations()) {
    if (m.version <= current.value()) continue;
    if (Status s = db.exec("BEGIN IMMEDIATE"); !s.ok()) return s.errors();
    Status s = db.exec(m.sql);
    if (s.ok()) {
      auto ins = db.prepare("INSERT INTO schema_version (version, name, applied_ms) VALUES (?, ?, ?)");
      if (!ins.ok()) s = ins.errors();
      else s = ins.value().bind(1, m.version).bind(2, m.name).bind(3, now_ms).run();
    }
    if (s.ok()) s = db.exec("COMMIT");
    if (!s.ok()) {
      (void)db.exec("ROLLBACK");
      Diagnostics d = s.errors();
      d.front().element = "migration " + std::string(m.name);
      return d;
    }
  }
  return latest;
}

}  // namespace strider::store
