#pragma once
// The GA server's SQLite store: one writer thread with group commit (see
// writer.hpp), readers on their own connections.
//
// Durability: WAL with synchronous=FULL by default. With NORMAL a COMMIT is
// safe against a killed process but the last transactions may vanish on
// power loss or an OS crash; since the server tells a client "result stored,
// forget it" only after COMMIT, an ack must survive that too, so FULL.
// Group commit keeps it cheap: one WAL fsync per batch of results.
//
// Write sequence that makes kill -9 harmless (docs/optimiser.md):
//   create_run:        run row + generation 0 row + its individuals + the
//                      optimiser state at the start of generation 0;
//   record_result:     one individual's fitness + the run's counters;
//   advance_generation: completed generation's summary + next generation's
//                      individuals + optimiser state + runs.generation, all
//                      in one transaction (never half-advanced);
//   finish_run:        last summary + final state + state 'done';
//   rewind_run:        back to a generation's saved start state (a liar).
// Every generation's start state is kept in generation_states too.
// On open, outstanding leases expire and leased individuals become pending.
#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "server/opt/optimizer.hpp"
#include "server/store/store_reader.hpp"
#include "server/store/store_types.hpp"
#include "server/store/writer.hpp"

namespace strider::store {

struct StoreOptions {
  Durability durability = Durability::full;
  std::size_t max_batch = 10000;
  // Crash recovery on open (outstanding leases expire, leased individuals
  // become pending). Only the server may do this: a CLI process opening the
  // file while a server runs must leave the server's live leases alone.
  bool recover_leases = true;
  // Milliseconds since the epoch; replaceable for tests.
  std::function<std::int64_t()> clock_ms = [] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  };
};

class Store {
 public:
  // Creates the file if needed, applies migrations, recovers leases.
  static Result<std::unique_ptr<Store>> open(const std::string& path, StoreOptions options = {});
  ~Store();

  const RecoveryReport& recovery() const { return recovery_; }
  const std::string& path() const { return path_; }
  Writer& writer() { return *writer_; }
  // A new read connection, for one thread.
  Result<std::unique_ptr<StoreReader>> reader() const { return StoreReader::open(path_); }

  // --- writes: each future (and completion) fires after COMMIT ---
  using Completion = Writer::Completion;

  // Inserts or keeps (same hash) a model; returns 1 if inserted, 0 if present.
  std::future<WriteResult> put_model(std::string hash, std::string name, std::string xml, Completion done = {});
  // Returns the new run id. `optimizer` must be at generation 0.
  std::future<WriteResult> create_run(const RunInfo& info, const opt::Optimizer& optimizer, Completion done = {});
  // Records one result: 1 recorded, 0 if the individual already had one
  // (a re-issued lease answered twice). Unknown individual or non-finite
  // fitness: error.
  std::future<WriteResult> record_result(const EvaluationResult& result, Completion done = {});
  // `optimizer` has just advanced from generation g (summary) to g+1.
  // Returns 1, or 0 if the run was already at g+1 (a retried advance).
  std::future<WriteResult> advance_generation(std::int64_t run, const opt::GenerationSummary& completed,
                                              const opt::Optimizer& optimizer, Completion done = {});
  // The same with the optimiser's state already saved by the caller (it is
  // large: one save per generation is enough).
  std::future<WriteResult> advance_generation(std::int64_t run, const opt::GenerationSummary& completed,
                                              const opt::Optimizer& optimizer, std::vector<std::uint8_t> saved_state,
                                              Completion done = {});
  // The optimiser is done(): stores the last summary, final state, and `state`.
  std::future<WriteResult> finish_run(std::int64_t run, const opt::GenerationSummary& completed,
                                      const opt::Optimizer& optimizer, RunState state = RunState::done,
                                      Completion done = {});
  std::future<WriteResult> set_run_state(std::int64_t run, RunState state, Completion done = {});
  // A campaign, its first run (on the campaign's model) and round 0, in one
  // transaction; returns the campaign id.
  std::future<WriteResult> create_campaign(const CampaignInfo& campaign, const RunInfo& first_run,
                                           const opt::Optimizer& optimizer, Completion done = {});
  // Closes round `advance.round` with its outcome and, in the same
  // transaction, starts the next round (model, run, round row) or ends the
  // campaign. Returns 1, or 0 if that round was already closed or the
  // campaign is not running (a retried advance).
  std::future<WriteResult> advance_campaign(const CampaignAdvance& advance, const opt::Optimizer* next_optimizer,
                                            Completion done = {});
  // A campaign from a record (strider campaign import): its models, the
  // campaign row and its rounds without runs, in one transaction. A running
  // campaign's last round is left open, so a server advances it as it would
  // a finished round. Returns the new campaign id.
  std::future<WriteResult> import_campaign(const CampaignInfo& campaign, const std::vector<CampaignRound>& rounds,
                                           const std::vector<std::pair<std::string, std::string>>& models,
                                           Completion done = {});
  // Pause, resume or cancel a campaign (with the run of its open round),
  // and with `outcome` also say why (a server that cannot plan the next
  // round pauses the campaign saying so). Returns 1, or 0 if the campaign
  // had already ended.
  std::future<WriteResult> set_campaign_state(std::int64_t campaign, CampaignState state,
                                              const std::optional<std::string>& outcome = std::nullopt,
                                              Completion done = {});
  // More tries or bridging rounds for a campaign that ended without a
  // good-quality gait (the method repeats runs until one is good quality;
  // --max-tries is only a budget): in phase 1 either, while bridging
  // (phase 2, no good-quality round) bridging rounds only. max_tries and
  // bridge_rounds take the new values, the campaign runs again and its last
  // round is reopened, so a server plans what follows it as it would have
  // with those limits from the start. Returns 1, or 0 if the campaign is not
  // such a campaign, a value is below the campaign's or neither is above it.
  std::future<WriteResult> extend_campaign(std::int64_t campaign, int max_tries, int bridge_rounds,
                                           Completion done = {});
  // Returns the client's id (existing one for the same name and fingerprint).
  std::future<WriteResult> register_client(std::string name, std::string build_fingerprint, Completion done = {});
  std::future<WriteResult> flag_client(std::int64_t client, std::string reason, Completion done = {});
  // Leases the given pending individuals of (run, generation) to a client;
  // returns the lease id. Individuals no longer pending are skipped.
  std::future<WriteResult> issue_lease(std::int64_t run, int generation, std::vector<int> indices, std::int64_t client,
                                       std::int64_t deadline_ms, Completion done = {});
  std::future<WriteResult> complete_lease(std::int64_t lease, Completion done = {});
  // Leases past their deadline expire; returns individuals made pending again.
  std::future<WriteResult> expire_leases(std::int64_t now_ms, Completion done = {});
  // A second client reproduced (verified) or contradicted (rejected) a result.
  std::future<WriteResult> mark_verified(std::int64_t run, int generation, int index, std::int64_t client,
                                         Completion done = {});
  std::future<WriteResult> mark_rejected(std::int64_t run, int generation, int index, std::int64_t client,
                                         Completion done = {});

  // --- batched writes for the server (one request, one statement per row) ---

  // Records many results in one request; returns how many were recorded
  // (the rest already had a result). The runs' counters and best are
  // updated once per run. Unknown individual or non-finite fitness: error,
  // and nothing of the batch is recorded.
  std::future<WriteResult> record_results(std::vector<EvaluationResult> results, Completion done = {});
  // Persists a lease with the server's id (leases + lease_items rows);
  // individuals stay 'pending' (the lease, not the individual, is the record).
  std::future<WriteResult> record_lease(LeaseRecord lease, Completion done = {});
  // Marks outstanding leases 'completed' or 'expired'; returns rows changed.
  std::future<WriteResult> close_leases(std::vector<std::int64_t> leases, std::string state, Completion done = {});
  // A client was found lying: its results in (run, generation) become pending
  // again (fitness cleared, carried elites untouched), the run's evaluation
  // count and best are corrected. Returns the number of results discarded.
  std::future<WriteResult> discard_results(std::int64_t run, int generation, std::int64_t client,
                                           Completion done = {});

  // A caught liar's unchecked results are evaluated again. The run goes back
  // to the start of `generation` (at most its current one) with the
  // optimiser state `state` saved then: later generations' individuals,
  // summaries and states are deleted, their outstanding leases expire,
  // `client`'s unverified results in `generation` become pending, and the
  // run's generation, evaluation count and best are recomputed. One
  // transaction. Returns the number of results of `generation` discarded.
  std::future<WriteResult> rewind_run(std::int64_t run, int generation, std::int64_t client,
                                      std::vector<std::uint8_t> state, Completion done = {});

  // Replaces the server heartbeat and the given runs' live statistics
  // (updated_ms is taken from the store's clock).
  std::future<WriteResult> update_live_stats(ServerHeartbeat heartbeat, Completion done = {});

  // --- reads on the store's own reader (serialised by a mutex) ---
  Result<RunStatus> run_status(std::int64_t run);
  Result<std::vector<SpeciesBest>> best_verified_per_species();
  Result<std::optional<GenomeRecord>> best_genome(std::int64_t run);
  Result<ResumePoint> resume_point(std::int64_t run);

 private:
  Store() = default;
  std::string path_;
  StoreOptions options_;
  RecoveryReport recovery_;
  std::unique_ptr<Writer> writer_;
  std::mutex reader_mutex_;
  std::unique_ptr<StoreReader> reader_;
};

// Restores the optimiser saved at the resume point and re-tells every fitness
// recorded since: the continuation is the one the interrupted server would
// have produced. A value that contradicts the saved state is an error.
Result<std::unique_ptr<opt::Optimizer>> resume_optimizer(const ResumePoint& point);

}  // namespace strider::store
