#include "server/store/writer.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <latch>
#include <vector>

#include "server/store/migrations.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::store {
namespace {

struct Fixture {
  testing::TempDir dir;
  std::string path = dir.file("w.db");
  Fixture() {
    auto db = SqliteDb::open(path, true, Durability::full, false);
    EXPECT_TRUE(db.ok());
    EXPECT_TRUE(db.value().exec("CREATE TABLE t (v INTEGER UNIQUE)").ok());
  }
  SqliteDb connect() { return std::move(SqliteDb::open(path, false, Durability::full, false)).value(); }
};

Writer::Request insert(int v) {
  return [v](SqliteDb& db) -> WriteResult {
    auto st = db.cached("INSERT INTO t (v) VALUES (?)");
    if (!st.ok()) return st.errors();
    st.value()->bind(1, v);
    if (Status s = st.value()->run(); !s.ok()) return s.errors();
    return db.last_insert_rowid();
  };
}

std::int64_t count_rows(SqliteDb& db, int v) {
  auto st = db.prepare("SELECT count(*) FROM t WHERE v = ?");
  st.value().bind(1, v);
  EXPECT_TRUE(st.value().step().value());
  return st.value().column_int64(0);
}

TEST(Writer, BatchesEverythingPendingIntoOneTransaction) {
  Fixture f;
  std::latch release(1);
  std::vector<std::future<WriteResult>> futures;
  {
    Writer w(f.connect());
    // The first request holds the writer, so the next 100 queue up.
    std::latch started(1);
    futures.push_back(w.submit([&](SqliteDb& db) {
      started.count_down();
      release.wait();
      return insert(0)(db);
    }));
    started.wait();
    for (int i = 1; i <= 100; ++i) futures.push_back(w.submit(insert(i)));
    release.count_down();
    for (auto& fu : futures) ASSERT_TRUE(fu.get().ok());
    const auto stats = w.stats();
    EXPECT_EQ(stats.requests, 101);
    EXPECT_EQ(stats.transactions, 2);
    EXPECT_EQ(stats.largest_batch, 100);
  }
}

TEST(Writer, CompletionFiresOnlyAfterCommit) {
  Fixture f;
  SqliteDb reader = f.connect();
  std::atomic<int> seen_committed{0};
  std::atomic<int> calls{0};
  {
    Writer w(f.connect());
    std::vector<std::future<WriteResult>> futures;
    for (int i = 0; i < 50; ++i)
      futures.push_back(w.submit(insert(i), [&, i](const WriteResult& r) {
        ++calls;
        // A separate connection sees only committed data (WAL snapshot).
        SqliteDb probe = std::move(SqliteDb::open(f.path, false, Durability::full, true)).value();
        if (r.ok() && count_rows(probe, i) == 1) ++seen_committed;
      }));
    for (auto& fu : futures) fu.get();
  }
  EXPECT_EQ(calls, 50);
  EXPECT_EQ(seen_committed, 50);
  EXPECT_EQ(count_rows(reader, 49), 1);
}

TEST(Writer, AFailingRequestIsRolledBackAloneAndReported) {
  Fixture f;
  std::latch release(1);
  std::future<WriteResult> a, dup, b;
  {
    Writer w(f.connect());
    std::latch started(1);
    auto hold = w.submit([&](SqliteDb&) -> WriteResult {
      started.count_down();
      release.wait();
      return std::int64_t{0};
    });
    started.wait();
    a = w.submit(insert(1));
    // Half-done request: inserts 2, then violates UNIQUE; its insert of 2 must vanish.
    dup = w.submit([](SqliteDb& db) -> WriteResult {
      if (auto r = insert(2)(db); !r.ok()) return r;
      return insert(1)(db);
    });
    b = w.submit(insert(3));
    release.count_down();
    EXPECT_TRUE(hold.get().ok());
  }
  EXPECT_TRUE(a.get().ok());
  auto d = dup.get();
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.errors()[0].message, "UNIQUE constraint failed: t.v");
  EXPECT_TRUE(b.get().ok());
  SqliteDb reader = f.connect();
  EXPECT_EQ(count_rows(reader, 1), 1);
  EXPECT_EQ(count_rows(reader, 2), 0);
  EXPECT_EQ(count_rows(reader, 3), 1);
}

TEST(Writer, DestructorDrainsTheQueue) {
  Fixture f;
  std::vector<std::future<WriteResult>> futures;
  {
    Writer w(f.connect());
    for (int i = 0; i < 300; ++i) futures.push_back(w.submit(insert(i)));
  }
  for (auto& fu : futures) EXPECT_TRUE(fu.get().ok());
  SqliteDb reader = f.connect();
  EXPECT_EQ(count_rows(reader, 299), 1);
}

}  // namespace
}  // namespace strider::store
