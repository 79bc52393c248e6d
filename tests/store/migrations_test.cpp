#include "server/store/migrations.hpp"

#include <gtest/gtest.h>

#include "server/store/store.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::store {
namespace {

TEST(Migrations, AreNumberedFromOneWithoutGaps) {
  ASSERT_FALSE(migrations().empty());
  for (std::size_t i = 0; i < migrations().size(); ++i) {
    EXPECT_EQ(migrations()[i].version, static_cast<int>(i + 1));
    EXPECT_FALSE(migrations()[i].sql.empty());
  }
  EXPECT_EQ(migrations()[0].name, "001_initial");
  EXPECT_NE(migrations()[0].sql.find("CREATE TABLE individuals"), std::string_view::npos);
}

TEST(Migrations, ApplyToAnEmptyDatabaseAndReopenIsIdempotent) {
  testing::TempDir dir;
  const std::string path = dir.file("s.db");
  const int latest = migrations().back().version;
  {
    auto store = Store::open(path);
    ASSERT_TRUE(store.ok()) << to_string(store.errors());
  }
  for (int i = 0; i < 2; ++i) {
    auto store = Store::open(path);
    ASSERT_TRUE(store.ok()) << to_string(store.errors());
    auto reader = store.value()->reader();
    ASSERT_TRUE(reader.ok());
    EXPECT_EQ(reader.value()->schema_version().value(), latest);
    auto st = reader.value()->db().prepare("SELECT count(*), min(version), max(version) FROM schema_version");
    ASSERT_TRUE(st.ok());
    ASSERT_TRUE(st.value().step().value());
    EXPECT_EQ(st.value().column_int64(0), static_cast<std::int64_t>(migrations().size()));
    EXPECT_EQ(st.value().column_int64(1), 1);
    EXPECT_EQ(st.value().column_int64(2), latest);
    auto mode = reader.value()->db().prepare("PRAGMA journal_mode");
    ASSERT_TRUE(mode.value().step().value());
    EXPECT_EQ(mode.value().column_text(0), "wal");
  }
}

TEST(Migrations, NewerDatabaseIsRefused) {
  testing::TempDir dir;
  const std::string path = dir.file("s.db");
  {
    auto db = SqliteDb::open(path, true, Durability::full, false);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(apply_migrations(db.value(), 0).ok());
    ASSERT_TRUE(db.value().exec("INSERT INTO schema_version VALUES (999, '999_future', 0)").ok());
  }
  auto store = Store::open(path);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.errors()[0].str(), path + ": database schema version 999 is newer than this build (knows up to " +
                                         std::to_string(migrations().back().version) + ")");
}

TEST(Migrations, AFailingMigrationLeavesTheVersionUnchanged) {
  testing::TempDir dir;
  const std::string path = dir.file("s.db");
  auto db = SqliteDb::open(path, true, Durability::full, false);
  ASSERT_TRUE(db.ok());
  // A table in the way of 001 makes it fail half-way; nothing of it may stay.
  ASSERT_TRUE(db.value().exec("CREATE TABLE runs (x)").ok());
  auto v = apply_migrations(db.value(), 0);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.errors()[0].element, "migration 001_initial");
  EXPECT_EQ(schema_version(db.value()).value(), 0);
  auto st = db.value().prepare("SELECT count(*) FROM sqlite_master WHERE name = 'models'");
  ASSERT_TRUE(st.value().step().value());
  EXPECT_EQ(st.value().column_int64(0), 0);
}

}  // namespace
}  // namespace strider::store
