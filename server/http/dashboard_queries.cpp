#include "server/http/dashboard_queries.hpp"

#include "server/opt/cmaes_params.hpp"
#include "server/opt/ga_params.hpp"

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

int max_generations(const std::string& kind, const std::string& params) {
  if (kind == "cmaes") {
    const auto p = opt::CmaesParams::from_text(params);
    return p.ok() ? p.value().max_generations : opt::CmaesParams{}.max_generations;
  }
  const auto p = opt::GaParams::from_text(params);
  return p.ok() ? p.value().max_generations : opt::GaParams{}.max_generations;
}

}  // namespace

Result<std::vector<RunRow>> list_runs(store::StoreReader& reader) {
  store::SqliteDb& db = reader.db();
  Snapshot snapshot(db);
  auto st = db.prepare(
      "SELECT r.id, r.name, coalesce(m.name, r.objective, ''), r.model_hash, r.state, r.optimiser_kind, r.ga_params, "
      "r.generation, r.evaluations, r.best_fitness, r.parent_run, r.created_ms, r.updated_ms "
      "FROM runs r LEFT JOIN models m ON m.hash = r.model_hash ORDER BY r.id");
  if (!st.ok()) return st.errors();
  std::vector<RunRow> rows;
  for (;;) {
    auto row = st.value().step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    const store::SqliteStatement& s = st.value();
    RunRow r;
    r.id = s.column_int64(0);
    r.name = s.column_text(1);
    r.species = s.column_text(2);
    if (!s.is_null(3)) r.model_hash = s.column_text(3);
    r.state = store::parse_run_state(s.column_text(4)).value_or(store::RunState::pending);
    r.optimiser_kind = s.column_text(5);
    r.max_generations = max_generations(r.optimiser_kind, s.column_text(6));
    r.generation = static_cast<int>(s.column_int64(7));
    r.evaluations = s.column_int64(8);
    r.best_fitness = s.column_optional_double(9);
    if (!s.is_null(10)) r.parent_run = s.column_int64(10);
    r.created_ms = s.column_int64(11);
    r.updated_ms = s.column_int64(12);
    rows.push_back(std::move(r));
  }
  return rows;
}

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
