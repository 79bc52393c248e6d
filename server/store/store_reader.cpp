#include "server/store/store_reader.hpp"

#include <algorithm>
#include <type_traits>
#include <variant>

#include "common/core/reported_metrics.hpp"
#include "server/opt/cmaes_params.hpp"
#include "server/opt/ga_params.hpp"
#include "server/store/campaign_fields.hpp"
#include "server/store/run_fields.hpp"
#include "server/store/genome_blob.hpp"
#include "server/store/migrations.hpp"

namespace strider::store {
namespace {

// A read transaction for one snapshot; ends when it goes out of scope.
class ReadTransaction {
 public:
  explicit ReadTransaction(SqliteDb& db) : db_(db) { ok_ = db_.exec("BEGIN").ok(); }
  ~ReadTransaction() {
    db_.reset_cached();
    if (ok_) (void)db_.exec("COMMIT");
  }
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;

 private:
  SqliteDb& db_;
  bool ok_ = false;
};

Diagnostic not_found(std::string what) { return Diagnostic{"database", 0, std::move(what), "", "not found"}; }

std::optional<std::int64_t> optional_int(const SqliteStatement& st, int col) {
  if (st.is_null(col)) return std::nullopt;
  return st.column_int64(col);
}

// An individual's columns, each name after `prefix` ("b."), in the order
// read_individual reads them.
std::string individual_columns(const std::string& prefix = "") {
  std::string cols;
  for (const char* c : {"run", "generation", "idx", "fitness", "status", "genome", "fell", "distance_m"})
    cols += prefix + c + ", ";
  for (const char* m : kReportedMetricNames) cols += prefix + m + ", ";
  return cols + prefix + "evaluated_by, " + prefix + "verified_by";
}

// The individual whose columns (individual_columns) start at column `at`.
Result<GenomeRecord> read_individual(const SqliteStatement& st, int at = 0) {
  GenomeRecord g;
  int c = at;
  g.run = st.column_int64(c++);
  g.generation = static_cast<int>(st.column_int64(c++));
  g.index = static_cast<int>(st.column_int64(c++));
  g.fitness = st.column_double(c++);
  g.status = st.column_text(c++);
  const std::string where =
      "run " + std::to_string(g.run) + " generation " + std::to_string(g.generation) + " individual " + std::to_string(g.index);
  auto genes = decode_genome(st.column_blob(c++), where);
  if (!genes.ok()) return genes.errors();
  g.genes = std::move(genes).value();
  if (!st.is_null(c)) g.metrics.fell = st.column_int64(c) != 0;
  ++c;
  g.metrics.distance_m = st.column_optional_double(c++);
#define STRIDER_READ_METRIC(name) g.metrics.name = st.column_optional_double(c++);
  STRIDER_REPORTED_METRICS(STRIDER_READ_METRIC)
#undef STRIDER_READ_METRIC
  g.evaluated_by = optional_int(st, c++);
  g.verified_by = optional_int(st, c++);
  return g;
}

}  // namespace

Result<std::unique_ptr<StoreReader>> StoreReader::open(const std::string& path) {
  auto db = SqliteDb::open(path, false, Durability::full, true);
  if (!db.ok()) return db.errors();
  return std::unique_ptr<StoreReader>(new StoreReader(std::move(db).value()));
}

Result<int> StoreReader::schema_version() { return store::schema_version(db_); }

namespace {

// The limits a listing shows, read from a run's parameters by kind.
void read_limits(RunRow& r) {
  if (r.optimiser_kind == "cmaes") {
    const auto parsed = opt::CmaesParams::from_text(r.ga_params);
    const opt::CmaesParams p = parsed.ok() ? parsed.value() : opt::CmaesParams{};
    r.max_generations = p.max_generations;
    r.population_size = p.population_size;
  } else {
    const auto parsed = opt::GaParams::from_text(r.ga_params);
    const opt::GaParams p = parsed.ok() ? parsed.value() : opt::GaParams{};
    r.max_generations = p.max_generations;
    r.population_size = p.population_size;
  }
}

}  // namespace

Result<std::vector<RunRow>> StoreReader::run_rows(std::optional<std::int64_t> only) {
  ReadTransaction tx(db_);
  std::string sql = "SELECT r.id, " + column_list(run_fields(), "r") +
                    "r.state, coalesce(m.name, r.objective, ''), r.optimiser_kind, r.generation, r.evaluations, "
                    "r.best_fitness, r.created_ms, r.updated_ms FROM runs r LEFT JOIN models m ON m.hash = r.model_hash";
  if (only) sql += " WHERE r.id = ?";
  sql += " ORDER BY r.id";
  auto st = db_.prepare(sql);
  if (!st.ok()) return st.errors();
  if (only) st.value().bind(1, *only);
  std::vector<RunRow> rows;
  for (;;) {
    auto row = st.value().step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    const SqliteStatement& s = st.value();
    RunRow r;
    r.id = s.column_int64(0);
    const int c = read_fields(s, 1, static_cast<RunInfo&>(r), run_fields());
    r.state = parse_run_state(s.column_text(c)).value_or(RunState::pending);
    r.species = s.column_text(c + 1);
    r.optimiser_kind = s.column_text(c + 2);
    r.generation = static_cast<int>(s.column_int64(c + 3));
    r.evaluations = s.column_int64(c + 4);
    r.best_fitness = s.column_optional_double(c + 5);
    r.created_ms = s.column_int64(c + 6);
    r.updated_ms = s.column_int64(c + 7);
    read_limits(r);
    r.species_key = r.model_hash ? *r.model_hash : "objective:" + r.objective.value_or("");
    rows.push_back(std::move(r));
  }
  return rows;
}

Result<RunInfo> StoreReader::run_info(std::int64_t run) {
  ReadTransaction tx(db_);
  static const std::string sql = "SELECT " + column_list(run_fields()) + "state, optimiser_kind FROM runs WHERE id = ?";
  auto st = db_.cached(sql);
  if (!st.ok()) return st.errors();
  auto row = st.value()->bind(1, run).step();
  if (!row.ok()) return row.errors();
  if (!row.value()) return Result<RunInfo>::failure(not_found("run " + std::to_string(run)));
  SqliteStatement& r = *st.value();
  RunInfo info;
  const int col = read_fields(r, 0, info, run_fields());
  info.state = parse_run_state(r.column_text(col)).value_or(RunState::pending);
  info.optimiser_kind = r.column_text(col + 1);
  r.reset();
  return info;
}

Result<std::optional<std::vector<std::uint8_t>>> StoreReader::generation_state(std::int64_t run, int generation) {
  ReadTransaction tx(db_);
  auto st = db_.cached("SELECT state FROM generation_states WHERE run = ? AND generation = ?");
  if (!st.ok()) return st.errors();
  auto row = st.value()->bind(1, run).bind(2, generation).step();
  if (!row.ok()) return row.errors();
  std::optional<std::vector<std::uint8_t>> state;
  if (row.value()) state = st.value()->column_blob(0);
  st.value()->reset();
  return state;
}

Result<std::vector<StoredResult>> StoreReader::generation_results(std::int64_t run, int generation) {
  ReadTransaction tx(db_);
  auto st = db_.cached(
      "SELECT idx, fitness, evaluated_by, status FROM individuals WHERE run = ? AND generation = ? AND carried = 0 "
      "AND status IN ('done', 'verified') ORDER BY idx");
  if (!st.ok()) return st.errors();
  st.value()->bind(1, run).bind(2, generation);
  std::vector<StoredResult> out;
  for (;;) {
    auto row = st.value()->step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    out.push_back({static_cast<int>(st.value()->column_int64(0)), st.value()->column_double(1),
                   optional_int(*st.value(), 2), st.value()->column_text(3) == "verified"});
  }
  st.value()->reset();
  return out;
}

Result<std::optional<int>> StoreReader::first_unchecked_generation(std::int64_t run, std::int64_t client) {
  ReadTransaction tx(db_);
  // Scans the run's rows (no index on evaluated_by): asked only when a
  // client is caught, or for flagged clients when a run is loaded.
  auto st = db_.cached(
      "SELECT min(generation) FROM individuals WHERE run = ?1 AND evaluated_by = ?2 AND carried = 0 "
      "AND status = 'done' AND generation >= (SELECT coalesce(max(generation), 0) FROM individuals "
      "WHERE run = ?1 AND evaluated_by = ?2 AND status = 'verified')");
  if (!st.ok()) return st.errors();
  auto row = st.value()->bind(1, run).bind(2, client).step();
  if (!row.ok()) return row.errors();
  std::optional<int> g;
  if (auto v = optional_int(*st.value(), 0)) g = static_cast<int>(*v);
  st.value()->reset();
  return g;
}

Result<std::optional<std::string>> StoreReader::model_xml(const std::string& hash) {
  ReadTransaction tx(db_);
  auto st = db_.cached("SELECT xml FROM models WHERE hash = ?");
  if (!st.ok()) return st.errors();
  auto row = st.value()->bind(1, hash).step();
  if (!row.ok()) return row.errors();
  std::optional<std::string> xml;
  if (row.value()) xml = st.value()->column_text(0);
  st.value()->reset();
  return xml;
}

Result<std::vector<FlaggedClient>> StoreReader::flagged_clients() {
  ReadTransaction tx(db_);
  auto st = db_.cached("SELECT id, name, coalesce(flag_reason, '') FROM clients WHERE flagged = 1 ORDER BY id");
  if (!st.ok()) return st.errors();
  std::vector<FlaggedClient> out;
  for (;;) {
    auto row = st.value()->step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    out.push_back({st.value()->column_int64(0), st.value()->column_text(1), st.value()->column_text(2)});
  }
  st.value()->reset();
  return out;
}

Result<std::optional<std::int64_t>> StoreReader::max_lease_id(std::int64_t lo, std::int64_t hi) {
  ReadTransaction tx(db_);
  auto st = db_.cached("SELECT max(id) FROM leases WHERE id BETWEEN ? AND ?");
  if (!st.ok()) return st.errors();
  auto row = st.value()->bind(1, lo).bind(2, hi).step();
  if (!row.ok()) return row.errors();
  std::optional<std::int64_t> id = optional_int(*st.value(), 0);
  st.value()->reset();
  return id;
}

Result<std::optional<double>> StoreReader::best_verified_fitness(std::int64_t run) {
  ReadTransaction tx(db_);
  auto st = db_.cached(
      "SELECT fitness FROM individuals WHERE run = ? AND status = 'verified' ORDER BY fitness DESC LIMIT 1");
  if (!st.ok()) return st.errors();
  auto row = st.value()->bind(1, run).step();
  if (!row.ok()) return row.errors();
  std::optional<double> f;
  if (row.value()) f = st.value()->column_optional_double(0);
  st.value()->reset();
  return f;
}

Result<RunStatus> StoreReader::run_status(std::int64_t run) {
  ReadTransaction tx(db_);
  RunStatus s;
  s.run = run;
  {
    auto st = db_.cached("SELECT name, state, generation, evaluations, best_fitness FROM runs WHERE id = ?");
    if (!st.ok()) return st.errors();
    auto row = st.value()->bind(1, run).step();
    if (!row.ok()) return row.errors();
    if (!row.value()) return Result<RunStatus>::failure(not_found("run " + std::to_string(run)));
    SqliteStatement& r = *st.value();
    s.name = r.column_text(0);
    s.state = parse_run_state(r.column_text(1)).value_or(RunState::pending);
    s.generation = static_cast<int>(r.column_int64(2));
    s.evaluations = r.column_int64(3);
    s.best_fitness = r.column_optional_double(4);
    r.reset();
  }
  {
    auto st = db_.cached(
        "SELECT best_fitness, mean_fitness FROM generations WHERE run = ? AND completed_ms IS NOT NULL "
        "ORDER BY idx DESC LIMIT 1");
    if (!st.ok()) return st.errors();
    auto row = st.value()->bind(1, run).step();
    if (!row.ok()) return row.errors();
    if (row.value()) {
      s.last_best_fitness = st.value()->column_optional_double(0);
      s.last_mean_fitness = st.value()->column_optional_double(1);
    }
    st.value()->reset();
  }
  {
    auto st = db_.cached(
        "SELECT count(*), count(fitness) FROM individuals WHERE run = ? AND generation = ?");
    if (!st.ok()) return st.errors();
    auto row = st.value()->bind(1, run).bind(2, s.generation).step();
    if (!row.ok()) return row.errors();
    s.population = static_cast<int>(st.value()->column_int64(0));
    s.generation_evaluated = static_cast<int>(st.value()->column_int64(1));
    st.value()->reset();
  }
  {
    auto st = db_.cached("SELECT count(*) FROM leases WHERE run = ? AND state = 'outstanding'");
    if (!st.ok()) return st.errors();
    auto row = st.value()->bind(1, run).step();
    if (!row.ok()) return row.errors();
    s.leases_outstanding = st.value()->column_int64(0);
    st.value()->reset();
  }
  return s;
}

Result<std::vector<std::int64_t>> StoreReader::runs_in_state(RunState state) {
  ReadTransaction tx(db_);
  auto st = db_.cached("SELECT id FROM runs WHERE state = ? ORDER BY id");
  if (!st.ok()) return st.errors();
  st.value()->bind(1, to_string(state));
  std::vector<std::int64_t> ids;
  for (;;) {
    auto row = st.value()->step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    ids.push_back(st.value()->column_int64(0));
  }
  st.value()->reset();
  return ids;
}

Result<std::optional<ServerHeartbeat>> StoreReader::server_heartbeat() {
  ReadTransaction tx(db_);
  auto st = db_.cached("SELECT pid, listen, started_ms, updated_ms, clients_connected FROM server_heartbeat WHERE id = 1");
  if (!st.ok()) return st.errors();
  auto row = st.value()->step();
  if (!row.ok()) return row.errors();
  if (!row.value()) {
    st.value()->reset();
    return std::optional<ServerHeartbeat>{};
  }
  ServerHeartbeat hb;
  hb.pid = st.value()->column_int64(0);
  hb.listen = st.value()->column_text(1);
  hb.started_ms = st.value()->column_int64(2);
  hb.updated_ms = st.value()->column_int64(3);
  hb.clients_connected = st.value()->column_int64(4);
  st.value()->reset();
  auto runs = db_.cached(
      "SELECT run, evaluations_per_s, clients_working, leases_outstanding, updated_ms FROM run_live_stats ORDER BY run");
  if (!runs.ok()) return runs.errors();
  for (;;) {
    auto r = runs.value()->step();
    if (!r.ok()) return r.errors();
    if (!r.value()) break;
    SqliteStatement& q = *runs.value();
    hb.runs.push_back({q.column_int64(0), q.column_double(1), q.column_int64(2), q.column_int64(3), q.column_int64(4)});
  }
  runs.value()->reset();
  return std::optional<ServerHeartbeat>{std::move(hb)};
}

Result<std::vector<SpeciesBest>> StoreReader::best_verified_per_species() {
  ReadTransaction tx(db_);
  static const std::string kBestColumns = individual_columns("b.");
  // Per run, one seek into the partial index of verified rows.
  auto st = db_.cached(std::string("SELECT coalesce(r.model_hash, 'objective:' || r.objective), "
                                   "coalesce(m.name, r.objective), ") +
                       kBestColumns +
                       " FROM runs r LEFT JOIN models m ON m.hash = r.model_hash "
                       "JOIN individuals b ON b.id = (SELECT i.id FROM individuals i "
                       "  WHERE i.run = r.id AND i.status = 'verified' ORDER BY i.fitness DESC LIMIT 1) "
                       "ORDER BY r.id");
  if (!st.ok()) return st.errors();
  std::vector<SpeciesBest> out;
  for (;;) {
    auto row = st.value()->step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    SqliteStatement& r = *st.value();
    SpeciesBest b;
    b.species = r.column_text(0);
    b.name = r.column_text(1);
    auto g = read_individual(r, 2);  // the individual's columns follow the two above
    if (!g.ok()) return g.errors();
    b.best = std::move(g).value();
    // Runs come in id order, so keeping the first of equal fitness keeps the lower run.
    auto it = std::find_if(out.begin(), out.end(), [&](const SpeciesBest& o) { return o.species == b.species; });
    if (it == out.end()) out.push_back(std::move(b));
    else if (b.best.fitness > it->best.fitness) *it = std::move(b);
  }
  st.value()->reset();
  std::sort(out.begin(), out.end(), [](const SpeciesBest& a, const SpeciesBest& b) { return a.species < b.species; });
  return out;
}

Result<GenomeRecord> StoreReader::individual(std::int64_t run, int generation, int index) {
  ReadTransaction tx(db_);  // nested inside another query's: BEGIN fails harmlessly
  static const std::string kColumns = individual_columns();
  auto st = db_.cached("SELECT " + kColumns +
                       " FROM individuals WHERE run = ? AND generation = ? AND idx = ?");
  if (!st.ok()) return st.errors();
  auto row = st.value()->bind(1, run).bind(2, generation).bind(3, index).step();
  if (!row.ok()) return row.errors();
  if (!row.value())
    return Result<GenomeRecord>::failure(not_found("run " + std::to_string(run) + " generation " +
                                                   std::to_string(generation) + " individual " + std::to_string(index)));
  auto g = read_individual(*st.value());
  st.value()->reset();
  return g;
}

Result<std::optional<GenomeRecord>> StoreReader::best_genome(std::int64_t run) {
  ReadTransaction tx(db_);
  auto st = db_.cached("SELECT best_generation, best_index FROM runs WHERE id = ?");
  if (!st.ok()) return st.errors();
  auto row = st.value()->bind(1, run).step();
  if (!row.ok()) return row.errors();
  if (!row.value()) return Result<std::optional<GenomeRecord>>::failure(not_found("run " + std::to_string(run)));
  if (st.value()->is_null(0)) return std::optional<GenomeRecord>();
  const int generation = static_cast<int>(st.value()->column_int64(0));
  const int index = static_cast<int>(st.value()->column_int64(1));
  st.value()->reset();
  auto g = individual(run, generation, index);
  if (!g.ok()) return g.errors();
  return std::optional<GenomeRecord>(std::move(g).value());
}

Result<ResumePoint> StoreReader::resume_point(std::int64_t run) {
  ReadTransaction tx(db_);
  ResumePoint p;
  p.run = run;
  {
    auto st = db_.cached("SELECT r.state, r.generation, o.state FROM runs r JOIN optimiser_states o ON o.run = r.id WHERE r.id = ?");
    if (!st.ok()) return st.errors();
    auto row = st.value()->bind(1, run).step();
    if (!row.ok()) return row.errors();
    if (!row.value()) return Result<ResumePoint>::failure(not_found("run " + std::to_string(run)));
    p.state = parse_run_state(st.value()->column_text(0)).value_or(RunState::pending);
    p.generation = static_cast<int>(st.value()->column_int64(1));
    p.optimiser_state = st.value()->column_blob(2);
    st.value()->reset();
  }
  auto st = db_.cached(
      "SELECT idx, fitness, evaluated_by, status FROM individuals WHERE run = ? AND generation = ? AND carried = 0 "
      "AND status IN ('done', 'verified') ORDER BY idx");
  if (!st.ok()) return st.errors();
  st.value()->bind(1, run).bind(2, p.generation);
  for (;;) {
    auto row = st.value()->step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    p.results.emplace_back(static_cast<int>(st.value()->column_int64(0)), st.value()->column_double(1));
    p.evaluated_by.push_back(optional_int(*st.value(), 2));
    p.verified.push_back(st.value()->column_text(3) == "verified");
  }
  st.value()->reset();
  return p;
}

namespace {
// SELECT id, the declared settings (campaign_fields.hpp), state and the
// morphing rounds' optimiser FROM campaigns.
const std::string& campaign_select() {
  static const std::string sql = [] {
    return "SELECT id, " + column_list(campaign_fields()) +
           "state, morph_optimiser_kind, morph_optimiser_params FROM campaigns";
  }();
  return sql;
}

CampaignInfo campaign_row(const SqliteStatement& r) {
  CampaignInfo c;
  c.id = r.column_int64(0);
  const int col = read_fields(r, 1, c, campaign_fields());
  c.state = parse_campaign_state(r.column_text(col)).value_or(CampaignState::running);
  if (!r.is_null(col + 1)) c.morph_optimiser = CampaignInfo::OptimiserSpec{r.column_text(col + 1), r.column_text(col + 2)};
  return c;
}
}  // namespace

Result<std::vector<CampaignInfo>> StoreReader::campaigns() {
  ReadTransaction tx(db_);
  auto st = db_.cached(campaign_select() + " ORDER BY id");
  if (!st.ok()) return st.errors();
  std::vector<CampaignInfo> out;
  for (;;) {
    auto row = st.value()->step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    out.push_back(campaign_row(*st.value()));
  }
  st.value()->reset();
  return out;
}

Result<CampaignInfo> StoreReader::campaign(std::int64_t campaign) {
  ReadTransaction tx(db_);
  auto st = db_.cached(campaign_select() + " WHERE id = ?");
  if (!st.ok()) return st.errors();
  auto row = st.value()->bind(1, campaign).step();
  if (!row.ok()) return row.errors();
  if (!row.value()) return Result<CampaignInfo>::failure(not_found("campaign " + std::to_string(campaign)));
  CampaignInfo c = campaign_row(*st.value());
  st.value()->reset();
  return c;
}

Result<std::vector<CampaignRound>> StoreReader::campaign_rounds(std::int64_t campaign) {
  ReadTransaction tx(db_);
  auto st = db_.cached(
      "SELECT round, phase, run, model_hash, best_speed_m_s, best_distance_m, good_quality, best_genome, best_fitness, "
      "best_fell, evaluations, wall_s FROM campaign_rounds WHERE campaign = ? ORDER BY round");
  if (!st.ok()) return st.errors();
  st.value()->bind(1, campaign);
  std::vector<CampaignRound> out;
  for (;;) {
    auto row = st.value()->step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    const SqliteStatement& r = *st.value();
    CampaignRound c;
    c.round = static_cast<int>(r.column_int64(0));
    c.phase = static_cast<int>(r.column_int64(1));
    c.run = r.is_null(2) ? 0 : r.column_int64(2);
    c.model_hash = r.column_text(3);
    c.best_speed_m_s = r.column_optional_double(4);
    c.best_distance_m = r.column_optional_double(5);
    if (!r.is_null(6)) c.good_quality = r.column_int64(6) != 0;
    if (!r.is_null(7)) {
      auto genes = decode_genome(r.column_blob(7), "campaign_rounds.best_genome");
      if (!genes.ok()) return genes.errors();
      c.best_genes = std::move(genes).value();
    }
    c.best_fitness = r.column_optional_double(8);
    if (!r.is_null(9)) c.best_fell = r.column_int64(9) != 0;
    c.evaluations = optional_int(r, 10);
    c.wall_s = r.column_optional_double(11);
    out.push_back(std::move(c));
  }
  st.value()->reset();
  return out;
}

}  // namespace strider::store
