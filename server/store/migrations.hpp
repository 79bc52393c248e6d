#pragma once
// Schema migrations. The SQL of db/NNN_name.sql is compiled into the binary
// (CMake turns db/*.sql into a generated header at configure time), so the
// server needs no files beside its database. Each migration runs in its own
// transaction together with its schema_version row: a crash leaves the
// schema at a whole version, never between two.
#include <span>
#include <string_view>

#include "common/core/result.hpp"
#include "server/store/sqlite_db.hpp"

namespace strider::store {

struct Migration {
  int version;            // NNN of the file name; 1, 2, 3 ... without gaps
  std::string_view name;  // file name without .sql
  std::string_view sql;
};

// All migrations known to this build, in order.
std::span<const Migration> migrations();

// Highest version recorded in schema_version (0 for an empty database).
Result<int> schema_version(SqliteDb& db);

// Brings the database to the latest version; returns it. A database newer
// than this build is refused (an old server must not write a newer schema).
Result<int> apply_migrations(SqliteDb& db, std::int64_t now_ms);

}  // namespace strider::store
