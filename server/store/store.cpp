#include "server/store/store.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

#include "common/core/byte_codec.hpp"
#include "common/core/reported_metrics.hpp"
#include "server/store/campaign_fields.hpp"
#include "server/store/run_fields.hpp"
#include "server/store/genome_blob.hpp"
#include "server/store/migrations.hpp"

namespace strider::store {
namespace {

Diagnostic store_error(std::string element, std::string message) {
  return Diagnostic{"store", 0, std::move(element), "", std::move(message)};
}

std::string individual_name(std::int64_t run, int generation, int index) {
  return "run " + std::to_string(run) + " generation " + std::to_string(generation) + " individual " +
         std::to_string(index);
}

// Runs a cached statement with bindings to completion.
template <class Bind>
Status exec_bound(SqliteDb& db, const std::string& sql, Bind&& bind) {
  auto st = db.cached(sql);
  if (!st.ok()) return st.errors();
  bind(*st.value());
  return st.value()->run();
}

Status insert_generation(SqliteDb& db, std::int64_t run, int generation, const std::vector<opt::Candidate>& candidates,
                         std::int64_t now_ms) {
  if (Status s = exec_bound(db, "INSERT INTO generations (run, idx, started_ms) VALUES (?, ?, ?)",
                            [&](SqliteStatement& st) { st.bind(1, run).bind(2, generation).bind(3, now_ms); });
      !s.ok())
    return s;
  auto st = db.cached(
      "INSERT INTO individuals (run, generation, idx, genome, carried, status, fitness) VALUES (?, ?, ?, ?, ?, ?, ?)");
  if (!st.ok()) return st.errors();
  for (const opt::Candidate& c : candidates) {
    st.value()->bind(1, run).bind(2, generation).bind(3, c.index).bind_blob(4, encode_genome(c.genes));
    st.value()->bind(5, c.fitness ? 1 : 0).bind(6, std::string_view(c.fitness ? "done" : "pending")).bind(7, c.fitness);
    if (Status s = st.value()->run(); !s.ok()) return s;
  }
  return Ok{};
}

Status complete_generation(SqliteDb& db, std::int64_t run, const opt::GenerationSummary& s, std::int64_t now_ms) {
  return exec_bound(db,
                    "UPDATE generations SET best_fitness = ?, mean_fitness = ?, completed_ms = ? WHERE run = ? AND idx = ?",
                    [&](SqliteStatement& st) {
                      st.bind(1, s.best_fitness).bind(2, s.mean_fitness).bind(3, now_ms).bind(4, run).bind(5, s.generation);
                    });
}

// A request refused before it reached the writer.
std::future<WriteResult> ready(WriteResult r, const Writer::Completion& done) {
  if (done) done(r);
  std::promise<WriteResult> p;
  p.set_value(std::move(r));
  return p.get_future();
}

// An evaluation's columns: fell, distance_m, then every reported metric.
std::vector<std::string> metric_columns() {
  std::vector<std::string> cols{"fell", "distance_m"};
  for (const char* m : kReportedMetricNames) cols.emplace_back(m);
  return cols;
}

// "fell = ?, distance_m = ?, ..." (or "= NULL, ..."), in metric_columns order.
std::string metric_assignments(const char* value) {
  std::string sql;
  for (const std::string& c : metric_columns()) sql += (sql.empty() ? "" : ", ") + c + " = " + value;
  return sql;
}

// The individual's result columns set by record_result(s): parameters 1
// (fitness), 2.. (metric_columns), then evaluated_by, evaluated_ms, run,
// generation, idx.
const std::string& record_sql() {
  static const std::string sql = "UPDATE individuals SET status = 'done', lease = NULL, fitness = ?, " +
                                 metric_assignments("?") +
                                 ", evaluated_by = ?, evaluated_ms = ? "
                                 "WHERE run = ? AND generation = ? AND idx = ? AND (status = 'pending' OR status = 'leased')";
  return sql;
}

void bind_record(SqliteStatement& st, const EvaluationResult& r, std::int64_t now_ms) {
  const EvaluationMetrics& m = r.metrics;
  int i = 1;
  st.bind(i++, r.fitness);
  if (m.fell) st.bind(i++, *m.fell ? 1 : 0); else st.bind_null(i++);
  st.bind(i++, m.distance_m);
#define STRIDER_BIND_METRIC(name) st.bind(i++, m.name);
  STRIDER_REPORTED_METRICS(STRIDER_BIND_METRIC)
#undef STRIDER_BIND_METRIC
  st.bind(i, r.client).bind(i + 1, now_ms).bind(i + 2, r.run).bind(i + 3, r.generation).bind(i + 4, r.index);
}

std::vector<std::uint8_t> encode_indices(const std::vector<int>& indices) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  for (int i : indices) w.u32(static_cast<std::uint32_t>(i));
  return out;
}

std::vector<int> decode_indices(const std::vector<std::uint8_t>& blob) {
  std::vector<int> out;
  ByteCursor r(blob);
  for (std::uint32_t u = 0; r.u32(u);) out.push_back(static_cast<int>(u));
  return out;
}

WriteResult changes_or(SqliteDb& db, Status s) {
  if (!s.ok()) return s.errors();
  return static_cast<std::int64_t>(db.changes());
}

}  // namespace

std::string_view to_string(RunState state) {
  switch (state) {
    case RunState::pending: return "pending";
    case RunState::running: return "running";
    case RunState::paused: return "paused";
    case RunState::done: return "done";
    case RunState::cancelled: return "cancelled";
  }
  return "pending";
}

std::optional<RunState> parse_run_state(std::string_view text) {
  for (RunState s : {RunState::pending, RunState::running, RunState::paused, RunState::done, RunState::cancelled})
    if (to_string(s) == text) return s;
  return std::nullopt;
}

std::string_view to_string(CampaignState state) {
  switch (state) {
    case CampaignState::running: return "running";
    case CampaignState::paused: return "paused";
    case CampaignState::done: return "done";
    case CampaignState::cancelled: return "cancelled";
  }
  return "running";
}

std::optional<CampaignState> parse_campaign_state(std::string_view text) {
  for (CampaignState s : {CampaignState::running, CampaignState::paused, CampaignState::done, CampaignState::cancelled})
    if (to_string(s) == text) return s;
  return std::nullopt;
}

namespace {
Status save_optimiser_state(SqliteDb& db, std::int64_t run, const std::vector<std::uint8_t>& state) {
  return exec_bound(db, "UPDATE optimiser_states SET state = ? WHERE run = ?",
                    [&](SqliteStatement& st) { st.bind_blob(1, state).bind(2, run); });
}

// Kept for every generation: a run may be rewound to it (rewind_run).
Status save_generation_state(SqliteDb& db, std::int64_t run, int generation, const std::vector<std::uint8_t>& state) {
  return exec_bound(db, "INSERT OR REPLACE INTO generation_states (run, generation, state) VALUES (?, ?, ?)",
                    [&](SqliteStatement& st) { st.bind(1, run).bind(2, generation).bind_blob(3, state); });
}

// Crash recovery, in one transaction: whatever was out when the previous
// server died becomes re-issuable. Its results, if they arrive, are still
// accepted (record_result accepts pending individuals).
Status recover(SqliteDb& w, RecoveryReport& report) {
  Status s = w.exec("BEGIN IMMEDIATE");
  if (s.ok()) {
    auto st = w.prepare(
        "SELECT l.id, l.run, l.client, li.generation, li.indices, l.deadline_ms FROM leases l "
        "JOIN lease_items li ON li.lease = l.id WHERE l.state = 'outstanding' ORDER BY l.id");
    if (!st.ok()) {
      s = st.errors();
    } else {
      for (;;) {
        auto row = st.value().step();
        if (!row.ok()) {
          s = row.errors();
          break;
        }
        if (!row.value()) break;
        SqliteStatement& q = st.value();
        report.leases.push_back(LeaseRecord{q.column_int64(0), q.column_int64(1), q.column_int64(2),
                                            static_cast<int>(q.column_int64(3)), decode_indices(q.column_blob(4)),
                                            q.column_int64(5)});
      }
    }
  }
  if (s.ok()) s = w.exec("UPDATE individuals SET status = 'pending', lease = NULL WHERE status = 'leased'");
  report.individuals_reissued = w.changes();
  if (s.ok()) s = w.exec("UPDATE leases SET state = 'expired' WHERE state = 'outstanding'");
  report.leases_expired = w.changes();
  if (s.ok()) s = w.exec("COMMIT");
  if (!s.ok()) (void)w.exec("ROLLBACK");
  return s;
}
}  // namespace

Result<std::unique_ptr<Store>> Store::open(const std::string& path, StoreOptions options) {
  auto db = SqliteDb::open(path, true, options.durability, false);
  if (!db.ok()) return db.errors();
  const std::int64_t now = options.clock_ms();
  if (auto v = apply_migrations(db.value(), now); !v.ok()) return v.errors();

  std::unique_ptr<Store> store(new Store());
  store->path_ = path;
  store->options_ = std::move(options);
  if (store->options_.recover_leases) {
    if (Status s = recover(db.value(), store->recovery_); !s.ok()) return s.errors();
  }
  store->writer_ = std::make_unique<Writer>(std::move(db).value(), store->options_.max_batch);
  auto reader = StoreReader::open(path);
  if (!reader.ok()) return reader.errors();
  store->reader_ = std::move(reader).value();
  return store;
}

Store::~Store() = default;

std::future<WriteResult> Store::put_model(std::string hash, std::string name, std::string xml, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [hash = std::move(hash), name = std::move(name), xml = std::move(xml), now](SqliteDb& db) {
        return changes_or(db, exec_bound(db, "INSERT OR IGNORE INTO models (hash, name, xml, created_ms) VALUES (?, ?, ?, ?)",
                                         [&](SqliteStatement& st) { st.bind(1, hash).bind(2, name).bind(3, xml).bind(4, now); }));
      },
      std::move(done));
}

namespace {

// The optimiser of a new run, snapshot on the caller's thread (it may change
// once the write is queued).
struct NewRun {
  RunInfo info;
  std::string kind;
  std::vector<std::uint8_t> state;
  std::unique_ptr<opt::Optimizer> copy;
};

Result<std::shared_ptr<NewRun>> snapshot_new_run(const RunInfo& info, const opt::Optimizer& optimizer) {
  auto snap = std::make_shared<NewRun>();
  snap->info = info;
  snap->kind = std::string(optimizer.kind());
  snap->state = optimizer.save_state();
  auto copy = opt::Optimizer::restore(snap->state);
  if (!copy.ok()) return copy.errors();
  if (optimizer.generation() != 0)
    return Result<std::shared_ptr<NewRun>>::failure(store_error("run '" + info.name + "'", "optimiser is not at generation 0"));
  snap->copy = std::move(copy).value();
  return snap;
}

// The runs row (its declared settings, run_fields.hpp), its optimiser state
// and generation 0; returns the run id.
WriteResult insert_run(SqliteDb& db, const NewRun& n, std::int64_t now) {
  const RunInfo& r = n.info;
  static const std::string sql =
      insert_statement("runs", run_fields(), {"state", "optimiser_kind", "generation", "created_ms", "updated_ms"});
  Status s = exec_bound(db, sql, [&](SqliteStatement& st) {
    const int i = bind_fields(st, 1, r, run_fields());
    st.bind(i, to_string(r.state)).bind(i + 1, n.kind).bind(i + 2, 0).bind(i + 3, now).bind(i + 4, now);
  });
  if (!s.ok()) return s.errors();
  const std::int64_t run = db.last_insert_rowid();
  s = exec_bound(db, "INSERT INTO optimiser_states (run, state) VALUES (?, ?)",
                 [&](SqliteStatement& st) { st.bind(1, run).bind_blob(2, n.state); });
  if (!s.ok()) return s.errors();
  if (s = save_generation_state(db, run, 0, n.state); !s.ok()) return s.errors();
  if (Status g = insert_generation(db, run, 0, n.copy->ask(), now); !g.ok()) return g.errors();
  return run;
}

Status insert_round(SqliteDb& db, std::int64_t campaign, int round, int phase, std::int64_t run,
                    const std::string& model_hash) {
  return exec_bound(db, "INSERT INTO campaign_rounds (campaign, round, phase, run, model_hash) VALUES (?, ?, ?, ?, ?)",
                    [&](SqliteStatement& st) {
                      st.bind(1, campaign).bind(2, static_cast<std::int64_t>(round)).bind(3, static_cast<std::int64_t>(phase));
                      st.bind(4, run).bind(5, model_hash);
                    });
}

// One campaigns row: the declared settings (campaign_fields.hpp), the state,
// the morphing rounds' optimiser and the times.
Status insert_campaign(SqliteDb& db, const CampaignInfo& c, std::int64_t now) {
  static const std::string sql = insert_statement(
      "campaigns", campaign_fields(), {"state", "morph_optimiser_kind", "morph_optimiser_params", "created_ms", "updated_ms"});
  return exec_bound(
      db, sql,
      [&](SqliteStatement& st) {
        int i = bind_fields(st, 1, c, campaign_fields());
        st.bind(i++, std::string(to_string(c.state)));
        if (c.morph_optimiser) st.bind(i, c.morph_optimiser->kind).bind(i + 1, c.morph_optimiser->params);
        else st.bind_null(i).bind_null(i + 1);
        st.bind(i + 2, now).bind(i + 3, now);
      });
}

}  // namespace

std::future<WriteResult> Store::create_run(const RunInfo& info, const opt::Optimizer& optimizer, Completion done) {
  const std::int64_t now = options_.clock_ms();
  auto snap = snapshot_new_run(info, optimizer);
  if (!snap.ok()) return ready(WriteResult(snap.errors()), done);
  return writer_->submit([snap = snap.value(), now](SqliteDb& db) -> WriteResult { return insert_run(db, *snap, now); },
                         std::move(done));
}

std::future<WriteResult> Store::create_campaign(const CampaignInfo& campaign, const RunInfo& first_run,
                                                const opt::Optimizer& optimizer, Completion done) {
  const std::int64_t now = options_.clock_ms();
  auto snap = snapshot_new_run(first_run, optimizer);
  if (!snap.ok()) return ready(WriteResult(snap.errors()), done);
  if (!first_run.model_hash || *first_run.model_hash != campaign.model_hash)
    return ready(WriteResult::failure(store_error("campaign '" + campaign.name + "'", "its first run is not on its model")),
                 done);
  return writer_->submit(
      [c = campaign, snap = snap.value(), now](SqliteDb& db) -> WriteResult {
        CampaignInfo row = c;  // a new campaign starts in phase 1 with its first run's optimiser
        row.state = CampaignState::running;
        row.phase = 1;
        row.optimiser_kind = snap->kind;
        row.outcome.reset();
        Status s = insert_campaign(db, row, now);
        if (!s.ok()) return s.errors();
        const std::int64_t id = db.last_insert_rowid();
        const WriteResult run = insert_run(db, *snap, now);
        if (!run.ok()) return run;
        if (Status r = insert_round(db, id, 0, 1, run.value(), c.model_hash); !r.ok()) return r.errors();
        return id;
      },
      std::move(done));
}

std::future<WriteResult> Store::advance_campaign(const CampaignAdvance& advance, const opt::Optimizer* next_optimizer,
                                                 Completion done) {
  const std::int64_t now = options_.clock_ms();
  std::shared_ptr<NewRun> snap;
  if (advance.next) {
    if (!next_optimizer)
      return ready(WriteResult::failure(store_error("campaign " + std::to_string(advance.campaign), "next round has no optimiser")),
                   done);
    auto s = snapshot_new_run(advance.next->run, *next_optimizer);
    if (!s.ok()) return ready(WriteResult(s.errors()), done);
    snap = s.value();
  }
  return writer_->submit(
      [a = advance, snap, now](SqliteDb& db) -> WriteResult {
        // Only a running campaign whose last round is `a.round`, still open:
        // a retried advance (after a crash, or twice) changes nothing.
        Status s = exec_bound(
            db,
            "UPDATE campaign_rounds SET best_speed_m_s = ?, best_distance_m = ?, good_quality = ?, completed_ms = ?, "
            "best_genome = ?, best_fitness = ?, best_fell = ?, "
            "evaluations = COALESCE((SELECT evaluations FROM runs WHERE id = campaign_rounds.run), evaluations), "
            "wall_s = COALESCE((SELECT (updated_ms - created_ms) / 1000.0 FROM runs WHERE id = campaign_rounds.run), wall_s) "
            "WHERE campaign = ? AND round = ? AND completed_ms IS NULL "
            "AND round = (SELECT MAX(round) FROM campaign_rounds WHERE campaign = ?) "
            "AND (SELECT state FROM campaigns WHERE id = ?) = 'running'",
            [&](SqliteStatement& st) {
              st.bind(1, a.best_speed_m_s).bind(2, a.best_distance_m).bind(3, static_cast<std::int64_t>(a.good_quality ? 1 : 0));
              st.bind(4, now);
              if (a.best_genes.empty()) st.bind_null(5); else st.bind_blob(5, encode_genome(a.best_genes));
              st.bind(6, a.best_fitness);
              if (a.best_fell) st.bind(7, static_cast<std::int64_t>(*a.best_fell ? 1 : 0)); else st.bind_null(7);
              st.bind(8, a.campaign).bind(9, static_cast<std::int64_t>(a.round)).bind(10, a.campaign);
              st.bind(11, a.campaign);
            });
        if (!s.ok()) return s.errors();
        if (db.changes() == 0) return std::int64_t{0};
        if (a.next) {
          s = exec_bound(db, "INSERT OR IGNORE INTO models (hash, name, xml, created_ms) VALUES (?, ?, ?, ?)",
                         [&](SqliteStatement& st) {
                           st.bind(1, a.next->model_hash).bind(2, a.next->model_name).bind(3, a.next->model_xml).bind(4, now);
                         });
          if (!s.ok()) return s.errors();
          const WriteResult run = insert_run(db, *snap, now);
          if (!run.ok()) return run;
          if (Status r = insert_round(db, a.campaign, a.round + 1, a.phase, run.value(), a.next->model_hash); !r.ok())
            return r.errors();
        }
        s = exec_bound(db, "UPDATE campaigns SET phase = ?, state = ?, outcome = ?, updated_ms = ? WHERE id = ?",
                       [&](SqliteStatement& st) {
                         st.bind(1, static_cast<std::int64_t>(a.phase)).bind(2, std::string(a.next ? "running" : "done"));
                         if (a.outcome.empty()) st.bind_null(3); else st.bind(3, a.outcome);
                         st.bind(4, now).bind(5, a.campaign);
                       });
        if (!s.ok()) return s.errors();
        return std::int64_t{1};
      },
      std::move(done));
}

std::future<WriteResult> Store::import_campaign(const CampaignInfo& campaign, const std::vector<CampaignRound>& rounds,
                                                const std::vector<std::pair<std::string, std::string>>& models,
                                                Completion done) {
  const std::int64_t now = options_.clock_ms();
  if (rounds.empty())
    return ready(WriteResult::failure(store_error("campaign '" + campaign.name + "'", "has no completed round to import")), done);
  return writer_->submit(
      [c = campaign, rounds, models, now](SqliteDb& db) -> WriteResult {
        for (const auto& [hash, xml] : models) {
          Status s = exec_bound(db, "INSERT OR IGNORE INTO models (hash, name, xml, created_ms) VALUES (?, ?, ?, ?)",
                                [&](SqliteStatement& st) { st.bind(1, hash).bind(2, c.name).bind(3, xml).bind(4, now); });
          if (!s.ok()) return s.errors();
        }
        Status s = insert_campaign(db, c, now);
        if (!s.ok()) return s.errors();
        const std::int64_t id = db.last_insert_rowid();
        for (std::size_t i = 0; i < rounds.size(); ++i) {
          const CampaignRound& r = rounds[i];
          const bool open = i + 1 == rounds.size() && c.state != CampaignState::done && c.state != CampaignState::cancelled;
          s = exec_bound(db,
                         "INSERT INTO campaign_rounds (campaign, round, phase, run, model_hash, best_genome, best_fitness, "
                         "best_fell, best_speed_m_s, best_distance_m, good_quality, completed_ms, evaluations, wall_s) "
                         "VALUES (?, ?, ?, NULL, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                         [&](SqliteStatement& st) {
                           st.bind(1, id).bind(2, static_cast<std::int64_t>(r.round)).bind(3, static_cast<std::int64_t>(r.phase));
                           st.bind(4, r.model_hash);
                           if (r.best_genes.empty()) st.bind_null(5); else st.bind_blob(5, encode_genome(r.best_genes));
                           st.bind(6, r.best_fitness);
                           if (r.best_fell) st.bind(7, static_cast<std::int64_t>(*r.best_fell ? 1 : 0)); else st.bind_null(7);
                           st.bind(8, r.best_speed_m_s).bind(9, r.best_distance_m);
                           // The open round keeps its outcome: it is done, only not yet followed.
                           if (!r.good_quality) st.bind_null(10);
                           else st.bind(10, static_cast<std::int64_t>(*r.good_quality ? 1 : 0));
                           if (open) st.bind_null(11); else st.bind(11, now);
                           st.bind(12, r.evaluations).bind(13, r.wall_s);
                         });
          if (!s.ok()) return s.errors();
        }
        return id;
      },
      std::move(done));
}

std::future<WriteResult> Store::set_campaign_state(std::int64_t campaign, CampaignState state,
                                                  const std::optional<std::string>& outcome, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [campaign, state, outcome, now](SqliteDb& db) -> WriteResult {
        // The campaign and the run of its open round change together.
        const std::string run_state = state == CampaignState::running ? "running"
                                      : state == CampaignState::paused ? "paused"
                                                                       : "cancelled";
        Status s = exec_bound(db,
                              "UPDATE runs SET state = ?, updated_ms = ? WHERE id = (SELECT run FROM campaign_rounds "
                              "WHERE campaign = ? AND completed_ms IS NULL) AND state IN ('pending', 'running', 'paused')",
                              [&](SqliteStatement& st) { st.bind(1, run_state).bind(2, now).bind(3, campaign); });
        if (!s.ok()) return s.errors();
        return changes_or(db, exec_bound(db,
                                         "UPDATE campaigns SET state = ?, updated_ms = ?, outcome = COALESCE(?, outcome) "
                                         "WHERE id = ? AND state IN ('running', 'paused')",
                                         [&](SqliteStatement& st) {
                                           st.bind(1, std::string(to_string(state))).bind(2, now);
                                           if (outcome) st.bind(3, *outcome); else st.bind_null(3);
                                           st.bind(4, campaign);
                                         }));
      },
      std::move(done));
}

std::future<WriteResult> Store::extend_campaign(std::int64_t campaign, int max_tries, int bridge_rounds,
                                                Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [campaign, max_tries, bridge_rounds, now](SqliteDb& db) -> WriteResult {
        // Only a campaign that ended without a good-quality gait: in phase
        // 1, which it does only after max_tries tries none of which was good
        // quality, to more of either; or while bridging (phase 2, no
        // good-quality round), to more bridging rounds only.
        auto changed = changes_or(
            db, exec_bound(db,
                           "UPDATE campaigns SET max_tries = ?1, bridge_rounds = ?2, state = 'running', outcome = NULL, "
                           "updated_ms = ?3 WHERE id = ?4 AND state = 'done' AND max_tries <= ?1 AND "
                           "bridge_rounds <= ?2 AND (max_tries < ?1 OR bridge_rounds < ?2) AND (phase = 1 OR "
                           "(max_tries = ?1 AND NOT EXISTS (SELECT 1 FROM campaign_rounds WHERE campaign = ?4 AND "
                           "good_quality = 1)))",
                           [&](SqliteStatement& st) {
                             st.bind(1, static_cast<std::int64_t>(max_tries))
                                 .bind(2, static_cast<std::int64_t>(bridge_rounds))
                                 .bind(3, now)
                                 .bind(4, campaign);
                           }));
        if (!changed.ok() || changed.value() == 0) return changed;
        Status s = exec_bound(db,
                              "UPDATE campaign_rounds SET completed_ms = NULL WHERE campaign = ? AND round = "
                              "(SELECT MAX(round) FROM campaign_rounds WHERE campaign = ?)",
                              [&](SqliteStatement& st) { st.bind(1, campaign).bind(2, campaign); });
        if (!s.ok()) return s.errors();
        return std::int64_t{1};
      },
      std::move(done));
}

std::future<WriteResult> Store::record_result(const EvaluationResult& result, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [r = result, now](SqliteDb& db) -> WriteResult {
        const std::string who = individual_name(r.run, r.generation, r.index);
        if (!std::isfinite(r.fitness)) return WriteResult::failure(store_error(who, "fitness is not finite"));
        Status s = exec_bound(db, record_sql(), [&](SqliteStatement& st) { bind_record(st, r, now); });
        if (!s.ok()) return s.errors();
        if (db.changes() == 0) {
          auto st = db.cached("SELECT count(*) FROM individuals WHERE run = ? AND generation = ? AND idx = ?");
          if (!st.ok()) return st.errors();
          auto row = st.value()->bind(1, r.run).bind(2, r.generation).bind(3, r.index).step();
          if (!row.ok()) return row.errors();
          const bool exists = st.value()->column_int64(0) > 0;
          st.value()->reset();
          if (!exists) return WriteResult::failure(store_error(who, "no such individual"));
          return std::int64_t{0};
        }
        // Counters kept in the runs row so status never counts 10^7 rows.
        // Best ties go to the earlier generation, then the lower index.
        s = exec_bound(db,
                       "UPDATE runs SET evaluations = evaluations + 1, updated_ms = ?1, "
                       "best_generation = CASE WHEN best_fitness IS NULL OR ?2 > best_fitness OR (?2 = best_fitness AND "
                       "(?3 < best_generation OR (?3 = best_generation AND ?4 < best_index))) THEN ?3 ELSE best_generation END, "
                       "best_index = CASE WHEN best_fitness IS NULL OR ?2 > best_fitness OR (?2 = best_fitness AND "
                       "(?3 < best_generation OR (?3 = best_generation AND ?4 < best_index))) THEN ?4 ELSE best_index END, "
                       "best_fitness = CASE WHEN best_fitness IS NULL OR ?2 > best_fitness THEN ?2 ELSE best_fitness END "
                       "WHERE id = ?5",
                       [&](SqliteStatement& st) {
                         st.bind(1, now).bind(2, r.fitness).bind(3, r.generation).bind(4, r.index).bind(5, r.run);
                       });
        if (!s.ok()) return s.errors();
        return std::int64_t{1};
      },
      std::move(done));
}

std::future<WriteResult> Store::advance_generation(std::int64_t run, const opt::GenerationSummary& completed,
                                                   const opt::Optimizer& optimizer, Completion done) {
  return advance_generation(run, completed, optimizer, optimizer.save_state(), std::move(done));
}

std::future<WriteResult> Store::advance_generation(std::int64_t run, const opt::GenerationSummary& completed,
                                                   const opt::Optimizer& optimizer,
                                                   std::vector<std::uint8_t> saved_state, Completion done) {
  const std::int64_t now = options_.clock_ms();
  // Snapshot what the transaction needs on the caller's (network) thread,
  // cheaply: the state bytes and the new generation's candidates, no restore.
  const int generation = optimizer.generation();
  if (generation != completed.generation + 1)
    return ready(WriteResult::failure(store_error("run " + std::to_string(run),
                                                  "optimiser is at generation " + std::to_string(generation) +
                                                      ", expected " + std::to_string(completed.generation + 1))),
                 done);
  auto candidates = std::make_shared<const std::vector<opt::Candidate>>(optimizer.ask());
  return writer_->submit(
      [run, completed, generation, state = std::move(saved_state), candidates, now](SqliteDb& db) -> WriteResult {
        const std::string who = "run " + std::to_string(run);
        // The guard on generation makes a retried advance a no-op.
        Status s = exec_bound(db,
                              "UPDATE runs SET generation = ?, updated_ms = ? WHERE id = ? AND generation = ?",
                              [&](SqliteStatement& st) {
                                st.bind(1, generation).bind(2, now).bind(3, run).bind(4, completed.generation);
                              });
        if (!s.ok()) return s.errors();
        if (db.changes() == 0) {
          auto st = db.cached("SELECT generation FROM runs WHERE id = ?");
          if (!st.ok()) return st.errors();
          auto row = st.value()->bind(1, run).step();
          if (!row.ok()) return row.errors();
          const bool already = row.value() && st.value()->column_int64(0) == generation;
          const bool exists = row.value();
          st.value()->reset();
          if (already) return std::int64_t{0};
          return WriteResult::failure(
              store_error(who, exists ? "is not at generation " + std::to_string(completed.generation) : "no such run"));
        }
        if (Status o = save_optimiser_state(db, run, state); !o.ok()) return o.errors();
        if (Status o = save_generation_state(db, run, generation, state); !o.ok()) return o.errors();
        if (Status c = complete_generation(db, run, completed, now); !c.ok()) return c.errors();
        if (Status g = insert_generation(db, run, generation, *candidates, now); !g.ok()) return g.errors();
        return std::int64_t{1};
      },
      std::move(done));
}

std::future<WriteResult> Store::finish_run(std::int64_t run, const opt::GenerationSummary& completed,
                                           const opt::Optimizer& optimizer, RunState state, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [run, completed, blob = optimizer.save_state(), state, now](SqliteDb& db) -> WriteResult {
        if (Status c = complete_generation(db, run, completed, now); !c.ok()) return c.errors();
        if (Status o = save_optimiser_state(db, run, blob); !o.ok()) return o.errors();
        return changes_or(db, exec_bound(db, "UPDATE runs SET state = ?, updated_ms = ? WHERE id = ?",
                                         [&](SqliteStatement& st) { st.bind(1, to_string(state)).bind(2, now).bind(3, run); }));
      },
      std::move(done));
}

std::future<WriteResult> Store::set_run_state(std::int64_t run, RunState state, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [run, state, now](SqliteDb& db) {
        return changes_or(db, exec_bound(db, "UPDATE runs SET state = ?, updated_ms = ? WHERE id = ?",
                                         [&](SqliteStatement& st) { st.bind(1, to_string(state)).bind(2, now).bind(3, run); }));
      },
      std::move(done));
}

std::future<WriteResult> Store::record_results(std::vector<EvaluationResult> results, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [results = std::move(results), now](SqliteDb& db) -> WriteResult {
        struct RunDelta {
          std::int64_t run;
          std::int64_t recorded = 0;
          const EvaluationResult* best = nullptr;  // best recorded in this batch
        };
        std::vector<RunDelta> deltas;
        auto update = db.cached(record_sql());
        if (!update.ok()) return update.errors();
        for (const EvaluationResult& r : results) {
          const std::string who = individual_name(r.run, r.generation, r.index);
          if (!std::isfinite(r.fitness)) return WriteResult::failure(store_error(who, "fitness is not finite"));
          SqliteStatement& st = *update.value();
          bind_record(st, r, now);
          if (Status s = st.run(); !s.ok()) return s.errors();
          if (db.changes() == 0) {
            auto q = db.cached("SELECT count(*) FROM individuals WHERE run = ? AND generation = ? AND idx = ?");
            if (!q.ok()) return q.errors();
            auto row = q.value()->bind(1, r.run).bind(2, r.generation).bind(3, r.index).step();
            if (!row.ok()) return row.errors();
            const bool exists = q.value()->column_int64(0) > 0;
            q.value()->reset();
            if (!exists) return WriteResult::failure(store_error(who, "no such individual"));
            continue;
          }
          auto d = std::find_if(deltas.begin(), deltas.end(), [&](const RunDelta& x) { return x.run == r.run; });
          if (d == deltas.end()) d = deltas.insert(deltas.end(), RunDelta{r.run});
          ++d->recorded;
          const EvaluationResult* b = d->best;
          if (!b || r.fitness > b->fitness ||
              (r.fitness == b->fitness && (r.generation < b->generation ||
                                           (r.generation == b->generation && r.index < b->index))))
            d->best = &r;
        }
        std::int64_t recorded = 0;
        for (const RunDelta& d : deltas) {
          recorded += d.recorded;
          const EvaluationResult& b = *d.best;
          Status s = exec_bound(
              db,
              "UPDATE runs SET evaluations = evaluations + ?6, updated_ms = ?1, "
              "best_generation = CASE WHEN best_fitness IS NULL OR ?2 > best_fitness OR (?2 = best_fitness AND "
              "(?3 < best_generation OR (?3 = best_generation AND ?4 < best_index))) THEN ?3 ELSE best_generation END, "
              "best_index = CASE WHEN best_fitness IS NULL OR ?2 > best_fitness OR (?2 = best_fitness AND "
              "(?3 < best_generation OR (?3 = best_generation AND ?4 < best_index))) THEN ?4 ELSE best_index END, "
              "best_fitness = CASE WHEN best_fitness IS NULL OR ?2 > best_fitness THEN ?2 ELSE best_fitness END "
              "WHERE id = ?5",
              [&](SqliteStatement& st) {
                st.bind(1, now).bind(2, b.fitness).bind(3, b.generation).bind(4, b.index).bind(5, d.run);
                st.bind(6, d.recorded);
              });
          if (!s.ok()) return s.errors();
        }
        return recorded;
      },
      std::move(done));
}

std::future<WriteResult> Store::record_lease(LeaseRecord lease, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [lease = std::move(lease), now](SqliteDb& db) -> WriteResult {
        Status s = exec_bound(db,
                              "INSERT INTO leases (id, run, client, issued_ms, deadline_ms, state) "
                              "VALUES (?, ?, ?, ?, ?, 'outstanding')",
                              [&](SqliteStatement& st) {
                                st.bind(1, lease.id).bind(2, lease.run).bind(3, lease.client).bind(4, now);
                                st.bind(5, lease.deadline_ms);
                              });
        if (!s.ok()) return s.errors();
        s = exec_bound(db, "INSERT INTO lease_items (lease, generation, indices) VALUES (?, ?, ?)",
                       [&](SqliteStatement& st) {
                         st.bind(1, lease.id).bind(2, lease.generation).bind_blob(3, encode_indices(lease.indices));
                       });
        if (!s.ok()) return s.errors();
        return lease.id;
      },
      std::move(done));
}

std::future<WriteResult> Store::close_leases(std::vector<std::int64_t> leases, std::string state, Completion done) {
  if (state != "completed" && state != "expired")
    return ready(WriteResult::failure(store_error("leases", "cannot close a lease as '" + state + "'")), done);
  return writer_->submit(
      [leases = std::move(leases), state = std::move(state)](SqliteDb& db) -> WriteResult {
        std::int64_t changed = 0;
        for (std::int64_t id : leases) {
          Status s = exec_bound(db, "UPDATE leases SET state = ? WHERE id = ? AND state = 'outstanding'",
                                [&](SqliteStatement& st) { st.bind(1, std::string_view(state)).bind(2, id); });
          if (!s.ok()) return s.errors();
          changed += db.changes();
        }
        return changed;
      },
      std::move(done));
}

namespace {

// A client's results in one generation made pending again (evaluated anew);
// `verified_too`: also the ones another client reproduced. Returns how many.
WriteResult reset_results(SqliteDb& db, std::int64_t run, int generation, std::int64_t client, bool verified_too) {
  const std::string sql = "UPDATE individuals SET status = 'pending', lease = NULL, fitness = NULL, " +
                          metric_assignments("NULL") +
                          ", evaluated_by = NULL, verified_by = NULL, evaluated_ms = NULL "
                          "WHERE run = ? AND generation = ? AND evaluated_by = ? AND carried = 0 AND status IN " +
                          (verified_too ? "('done', 'verified', 'rejected')" : "('done', 'rejected')");
  Status s = exec_bound(db, sql, [&](SqliteStatement& st) { st.bind(1, run).bind(2, generation).bind(3, client); });
  if (!s.ok()) return s.errors();
  return db.changes();
}

struct RowBest {
  std::optional<double> fitness;
  std::optional<std::int64_t> generation, index;
};

// The run's best from its rows, ties as record_result orders them.
Result<RowBest> best_from_rows(SqliteDb& db, std::int64_t run) {
  auto q = db.cached(
      "SELECT fitness, generation, idx FROM individuals WHERE run = ? AND fitness IS NOT NULL "
      "ORDER BY fitness DESC, generation ASC, idx ASC LIMIT 1");
  if (!q.ok()) return q.errors();
  auto row = q.value()->bind(1, run).step();
  if (!row.ok()) return row.errors();
  RowBest best;
  if (row.value()) {
    best.fitness = q.value()->column_double(0);
    best.generation = q.value()->column_int64(1);
    best.index = q.value()->column_int64(2);
  }
  q.value()->reset();
  return best;
}

// The run's evaluation count and best from its rows (rare: after a rewind).
Status recount_run(SqliteDb& db, std::int64_t run, std::int64_t now) {
  const auto best = best_from_rows(db, run);
  if (!best.ok()) return best.errors();
  return exec_bound(db,
                    "UPDATE runs SET evaluations = (SELECT count(*) FROM individuals WHERE run = ?1 AND carried = 0 "
                    "AND fitness IS NOT NULL), best_fitness = ?2, best_generation = ?3, best_index = ?4, "
                    "updated_ms = ?5 WHERE id = ?1",
                    [&](SqliteStatement& st) {
                      st.bind(1, run).bind(2, best.value().fitness).bind(3, best.value().generation);
                      st.bind(4, best.value().index).bind(5, now);
                    });
}

}  // namespace

std::future<WriteResult> Store::discard_results(std::int64_t run, int generation, std::int64_t client, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [run, generation, client, now](SqliteDb& db) -> WriteResult {
        const auto discarded = reset_results(db, run, generation, client, /*verified_too=*/true);
        if (!discarded.ok() || discarded.value() == 0) return discarded;
        // The run's best may have been one of them (rare: only when a client
        // is caught lying).
        const auto best = best_from_rows(db, run);
        if (!best.ok()) return best.errors();
        Status s = exec_bound(db,
                              "UPDATE runs SET evaluations = evaluations - ?, best_fitness = ?, best_generation = ?, "
                              "best_index = ?, updated_ms = ? WHERE id = ?",
                              [&](SqliteStatement& st) {
                                st.bind(1, discarded.value()).bind(2, best.value().fitness);
                                st.bind(3, best.value().generation).bind(4, best.value().index);
                                st.bind(5, now).bind(6, run);
                              });
        if (!s.ok()) return s.errors();
        return discarded;
      },
      std::move(done));
}

std::future<WriteResult> Store::rewind_run(std::int64_t run, int generation, std::int64_t client,
                                           std::vector<std::uint8_t> state, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [run, generation, client, state = std::move(state), now](SqliteDb& db) -> WriteResult {
        auto current = db.cached("SELECT generation FROM runs WHERE id = ?");
        if (!current.ok()) return current.errors();
        auto row = current.value()->bind(1, run).step();
        if (!row.ok()) return row.errors();
        if (!row.value()) return WriteResult::failure(store_error("run " + std::to_string(run), "no such run"));
        const std::int64_t at = current.value()->column_int64(0);
        current.value()->reset();
        if (generation < 0 || generation > at)
          return WriteResult::failure(store_error("run " + std::to_string(run), "cannot rewind to generation " +
                                                                                    std::to_string(generation) +
                                                                                    " from " + std::to_string(at)));
        auto bound = [&](const char* sql) {
          return exec_bound(db, sql, [&](SqliteStatement& st) { st.bind(1, run).bind(2, generation); });
        };
        if (generation < at) {
          for (const char* sql : {"DELETE FROM individuals WHERE run = ? AND generation > ?",
                                  "DELETE FROM generations WHERE run = ? AND idx > ?",
                                  "DELETE FROM generation_states WHERE run = ? AND generation > ?",
                                  "UPDATE generations SET best_fitness = NULL, mean_fitness = NULL, completed_ms = NULL "
                                  "WHERE run = ? AND idx = ?",
                                  "UPDATE runs SET generation = ?2 WHERE id = ?1"})
            if (Status s = bound(sql); !s.ok()) return s.errors();
          // Leases of the deleted generations: nothing to recover after a restart.
          if (Status s = exec_bound(db, "UPDATE leases SET state = 'expired' WHERE run = ? AND state = 'outstanding'",
                                    [&](SqliteStatement& st) { st.bind(1, run); });
              !s.ok())
            return s.errors();
          if (Status s = save_optimiser_state(db, run, state); !s.ok()) return s.errors();
        }
        // Results another client reproduced bit for bit are right: they stay.
        const auto discarded = reset_results(db, run, generation, client, /*verified_too=*/false);
        if (!discarded.ok()) return discarded;
        if (Status c = recount_run(db, run, now); !c.ok()) return c.errors();
        return discarded;
      },
      std::move(done));
}

std::future<WriteResult> Store::update_live_stats(ServerHeartbeat hb, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [hb = std::move(hb), now](SqliteDb& db) -> WriteResult {
        Status s = exec_bound(db,
                              "INSERT INTO server_heartbeat (id, pid, listen, started_ms, updated_ms, clients_connected) "
                              "VALUES (1, ?, ?, ?, ?, ?) ON CONFLICT (id) DO UPDATE SET pid = excluded.pid, "
                              "listen = excluded.listen, started_ms = excluded.started_ms, "
                              "updated_ms = excluded.updated_ms, clients_connected = excluded.clients_connected",
                              [&](SqliteStatement& st) {
                                st.bind(1, hb.pid).bind(2, hb.listen).bind(3, hb.started_ms).bind(4, now).bind(
                                    5, hb.clients_connected);
                              });
        if (!s.ok()) return s.errors();
        for (const RunLiveStats& r : hb.runs) {
          s = exec_bound(db,
                         "INSERT INTO run_live_stats (run, evaluations_per_s, clients_working, leases_outstanding, "
                         "updated_ms) VALUES (?, ?, ?, ?, ?) ON CONFLICT (run) DO UPDATE SET "
                         "evaluations_per_s = excluded.evaluations_per_s, clients_working = excluded.clients_working, "
                         "leases_outstanding = excluded.leases_outstanding, updated_ms = excluded.updated_ms",
                         [&](SqliteStatement& st) {
                           st.bind(1, r.run).bind(2, r.evaluations_per_s).bind(3, r.clients_working).bind(
                               4, r.leases_outstanding).bind(5, now);
                         });
          if (!s.ok()) return s.errors();
        }
        return std::int64_t{1};
      },
      std::move(done));
}

std::future<WriteResult> Store::register_client(std::string name, std::string fingerprint, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [name = std::move(name), fingerprint = std::move(fingerprint), now](SqliteDb& db) -> WriteResult {
        Status s = exec_bound(db,
                              "INSERT INTO clients (name, build_fingerprint, first_seen_ms, last_seen_ms) VALUES (?, ?, ?, ?) "
                              "ON CONFLICT (name, build_fingerprint) DO UPDATE SET last_seen_ms = excluded.last_seen_ms",
                              [&](SqliteStatement& st) { st.bind(1, name).bind(2, fingerprint).bind(3, now).bind(4, now); });
        if (!s.ok()) return s.errors();
        auto st = db.cached("SELECT id FROM clients WHERE name = ? AND build_fingerprint = ?");
        if (!st.ok()) return st.errors();
        auto row = st.value()->bind(1, name).bind(2, fingerprint).step();
        if (!row.ok()) return row.errors();
        const std::int64_t id = st.value()->column_int64(0);
        st.value()->reset();
        return id;
      },
      std::move(done));
}

std::future<WriteResult> Store::flag_client(std::int64_t client, std::string reason, Completion done) {
  return writer_->submit(
      [client, reason = std::move(reason)](SqliteDb& db) {
        return changes_or(db, exec_bound(db, "UPDATE clients SET flagged = 1, flag_reason = ? WHERE id = ?",
                                         [&](SqliteStatement& st) { st.bind(1, reason).bind(2, client); }));
      },
      std::move(done));
}

std::future<WriteResult> Store::issue_lease(std::int64_t run, int generation, std::vector<int> indices,
                                            std::int64_t client, std::int64_t deadline_ms, Completion done) {
  const std::int64_t now = options_.clock_ms();
  return writer_->submit(
      [run, generation, indices = std::move(indices), client, deadline_ms, now](SqliteDb& db) -> WriteResult {
        Status s = exec_bound(db,
                              "INSERT INTO leases (run, client, issued_ms, deadline_ms, state) VALUES (?, ?, ?, ?, 'outstanding')",
                              [&](SqliteStatement& st) { st.bind(1, run).bind(2, client).bind(3, now).bind(4, deadline_ms); });
        if (!s.ok()) return s.errors();
        const std::int64_t lease = db.last_insert_rowid();
        for (int idx : indices) {
          s = exec_bound(db,
                         "UPDATE individuals SET status = 'leased', lease = ? "
                         "WHERE run = ? AND generation = ? AND idx = ? AND status = 'pending'",
                         [&](SqliteStatement& st) { st.bind(1, lease).bind(2, run).bind(3, generation).bind(4, idx); });
          if (!s.ok()) return s.errors();
        }
        return lease;
      },
      std::move(done));
}

std::future<WriteResult> Store::complete_lease(std::int64_t lease, Completion done) {
  return writer_->submit(
      [lease](SqliteDb& db) -> WriteResult {
        Status s = exec_bound(db, "UPDATE individuals SET status = 'pending', lease = NULL WHERE lease = ? AND status = 'leased'",
                              [&](SqliteStatement& st) { st.bind(1, lease); });
        if (!s.ok()) return s.errors();
        return changes_or(db, exec_bound(db, "UPDATE leases SET state = 'completed' WHERE id = ? AND state = 'outstanding'",
                                         [&](SqliteStatement& st) { st.bind(1, lease); }));
      },
      std::move(done));
}

std::future<WriteResult> Store::expire_leases(std::int64_t now_ms, Completion done) {
  return writer_->submit(
      [now_ms](SqliteDb& db) -> WriteResult {
        Status s = exec_bound(db,
                              "UPDATE individuals SET status = 'pending', lease = NULL WHERE status = 'leased' AND lease IN "
                              "(SELECT id FROM leases WHERE state = 'outstanding' AND deadline_ms < ?)",
                              [&](SqliteStatement& st) { st.bind(1, now_ms); });
        if (!s.ok()) return s.errors();
        const std::int64_t reissued = db.changes();
        s = exec_bound(db, "UPDATE leases SET state = 'expired' WHERE state = 'outstanding' AND deadline_ms < ?",
                       [&](SqliteStatement& st) { st.bind(1, now_ms); });
        if (!s.ok()) return s.errors();
        return reissued;
      },
      std::move(done));
}

namespace {
// A second client's verdict on a recorded result: sets the status and who
// checked it, if the result is still in one of the states `from` allows.
Writer::Request mark_checked(std::int64_t run, int generation, int index, std::int64_t client, const char* status,
                             const char* from) {
  return [=](SqliteDb& db) {
    return changes_or(db, exec_bound(db,
                                     std::string("UPDATE individuals SET status = '") + status +
                                         "', verified_by = ? WHERE run = ? AND generation = ? AND idx = ? AND " + from,
                                     [&](SqliteStatement& st) {
                                       st.bind(1, client).bind(2, run).bind(3, generation).bind(4, index);
                                     }));
  };
}
}  // namespace

std::future<WriteResult> Store::mark_verified(std::int64_t run, int generation, int index, std::int64_t client,
                                              Completion done) {
  return writer_->submit(mark_checked(run, generation, index, client, "verified", "status = 'done'"), std::move(done));
}

std::future<WriteResult> Store::mark_rejected(std::int64_t run, int generation, int index, std::int64_t client,
                                              Completion done) {
  return writer_->submit(
      mark_checked(run, generation, index, client, "rejected", "status IN ('done', 'verified')"), std::move(done));
}

Result<RunStatus> Store::run_status(std::int64_t run) {
  std::lock_guard lock(reader_mutex_);
  return reader_->run_status(run);
}
Result<std::vector<SpeciesBest>> Store::best_verified_per_species() {
  std::lock_guard lock(reader_mutex_);
  return reader_->best_verified_per_species();
}
Result<std::optional<GenomeRecord>> Store::best_genome(std::int64_t run) {
  std::lock_guard lock(reader_mutex_);
  return reader_->best_genome(run);
}
Result<ResumePoint> Store::resume_point(std::int64_t run) {
  std::lock_guard lock(reader_mutex_);
  return reader_->resume_point(run);
}

Result<std::unique_ptr<opt::Optimizer>> resume_optimizer(const ResumePoint& point) {
  auto restored = opt::Optimizer::restore(point.optimiser_state);
  if (!restored.ok()) return restored.errors();
  std::unique_ptr<opt::Optimizer> o = std::move(restored).value();
  if (o->generation() != point.generation)
    return Result<std::unique_ptr<opt::Optimizer>>::failure(
        store_error("run " + std::to_string(point.run), "saved optimiser is at generation " +
                                                            std::to_string(o->generation()) + ", run row says " +
                                                            std::to_string(point.generation)));
  for (const auto& [index, fitness] : point.results)
    if (auto t = o->tell(index, fitness); !t.ok()) return t.errors();
  return o;
}

}  // namespace strider::store
