#include "server/http/dashboard_queries.hpp"

namespace strider::server::http {
namespace {

// One snapshot for the statements inside; ends at scope exit.
class Snapshot {
 public:
  explicit Snapshot(store::SqliteDb& db) : db_(db) { ok_ = db_.exec("BEGIN").ok(); }
  ~Snapshot() {
    if (ok_) (void)db_.exec("COMMIT");
  }
  Snapshot(const Snapshot&) = delete;
  Snapshot& operator=(const Snapshot&) = delete;

 private:
  store::SqliteDb& db_;
  bool ok_ = false;
};

}  // namespace

Result<std::vector<GenerationPoint>> generation_history(store::StoreReader& reader, std::int64_t run,
                                                        std::size_t max_points) {
  store::SqliteDb& db = reader.db();
  Snapshot snapshot(db);
  // The primary key (run, idx) makes this a range scan of one run's rows.
  auto st = db.prepare(
      "SELECT idx, best_fitness, mean_fitness, completed_ms FROM generations "
      "WHERE run = ? AND completed_ms IS NOT NULL ORDER BY idx");
  if (!st.ok()) return st.errors();
  st.value().bind(1, run);
  std::vector<GenerationPoint> all;
  for (;;) {
    auto row = st.value().step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    const store::SqliteStatement& s = st.value();
    all.push_back({static_cast<int>(s.column_int64(0)), s.column_optional_double(1), s.column_optional_double(2),
                   s.column_int64(3)});
  }
  if (max_points < 2 || all.size() <= max_points) return all;
  std::vector<GenerationPoint> thinned;
  thinned.reserve(max_points);
  const double step = static_cast<double>(all.size() - 1) / static_cast<double>(max_points - 1);
  for (std::size_t i = 0; i < max_points; ++i)
    thinned.push_back(all[static_cast<std::size_t>(static_cast<double>(i) * step + 0.5)]);
  return thinned;
}

}  // namespace strider::server::http
