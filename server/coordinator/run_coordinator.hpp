#pragma once
// One active run on the server: its optimiser, its lease table, the results
// of its current generation, the verification of candidate bests, and the
// generation advance. Used on the io thread only; writes go to the store and
// their effects (telling the optimiser, acknowledging) happen only in the
// commit completion, which the owner posts back to the io thread.
//
// Policies (docs/server.md):
// - leases: up to max_lease_items genomes of the run's model per WorkRequest,
//   due within lease_duration; Heartbeat extends; an expired lease's
//   unfinished genomes go back to the front of the queue, and the expired
//   lease stays known so its late results are still accepted (first wins).
// - stragglers: once the queue is empty, an idle client may get a duplicate
//   ("side") lease of a genome whose holder is disconnected or has had it for
//   longer than max(4 x the mean lease turnaround, min_straggler_age).
// - verification: a result that would become the run's best is re-evaluated
//   by a different client; the generation advances only once its best is
//   verified (or no other eligible client is connected). A mismatch is
//   decided by a third client; the client in the minority is flagged.
// - spot checks: a seeded draw (spot_check_draw.hpp) picks results of every
//   client to re-evaluate the same way, at the rate ClientTrust gives; they
//   do not hold the generation back but the run's end waits for them.
// - rewind: a flagged client's results since its last passed check are
//   evaluated again; if some lie in earlier generations the run goes back
//   to the earliest of them (its saved start state) and breeds again.
// - store failures: a failed write (lease, verdict, closing, advance, rewind,
//   end) is logged and the run hands out no more work (watch()).
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/core/result.hpp"
#include "common/protocol/messages.hpp"
#include "server/coordinator/client_link.hpp"
#include "server/coordinator/client_trust.hpp"
#include "server/opt/optimizer.hpp"
#include "server/sched/lease_table.hpp"
#include "server/sched/straggler_policy.hpp"
#include "server/store/store.hpp"

namespace strider::server {

using Clock = sched::Clock;

struct RunOptions {
  std::chrono::milliseconds lease_duration{60000};
  std::size_t max_lease_items = 256;  // cap on WorkRequest.max_genomes
  bool duplicate_stragglers = true;
  std::chrono::milliseconds min_straggler_age{1000};
  // A candidate best waits at most this long for another client to take its
  // verification (a connected client may never ask for work); after that the
  // generation advances with the best left unverified.
  std::chrono::milliseconds verification_wait{10000};
  // Spot checks waiting per evaluating client and run; further draws for it
  // are skipped (one wrong result is enough to catch a liar, and a lone
  // client's checks would otherwise pile up).
  std::size_t max_pending_checks_per_client = 64;
};

// What a run needs from the coordinator that owns it.
struct RunHooks {
  LogSink log;
  // Runs fn on the io thread (store completions arrive on the writer thread).
  std::function<void(std::function<void()>)> post;
  std::function<bool(std::int64_t client)> is_flagged;
  std::function<bool(std::int64_t client)> is_connected;
  // Is some connected, unflagged client outside `excluded`?
  std::function<bool(const std::set<std::int64_t>& excluded)> verifier_available;
  // Work was queued (wake parked WorkRequests).
  std::function<void()> work_available;
  // The run reached done() and finish_run committed.
  std::function<void(std::int64_t run)> finished;
  // Two verifications established that `client` returned a wrong fitness.
  std::function<void(std::int64_t client, const std::string& reason)> flag;
  // Trust in each client (spot-check rates); null: no spot checks.
  ClientTrust* trust = nullptr;
  // The time the waits are measured by (verification, the run's end); the
  // steady clock when unset. Tests give a fake one.
  std::function<Clock::time_point()> now;
};

// The outcome of a ResultBatch before it is written.
struct BatchOutcome {
  std::optional<std::string> reject;             // ResultReject reason; nothing else happens
  std::vector<store::EvaluationResult> record;   // first results: write, then tell, then ack
  std::vector<std::uint64_t> ack_ids;            // everything to acknowledge after the commit
};

class RunCoordinator {
 public:
  // Loads run `run` from the store (resume point, model, recovered leases)
  // and marks a pending run running.
  static Result<std::unique_ptr<RunCoordinator>> load(store::Store& store, store::StoreReader& reader,
                                                      std::int64_t run, RunOptions options, RunHooks hooks,
                                                      Clock::time_point now);

  std::int64_t id() const { return run_; }
  const std::string& model_hash() const { return model_hash_; }
  const std::string& model_text() const { return model_text_; }
  int generation() const { return optimizer_->generation(); }
  const opt::Optimizer& optimizer() const { return *optimizer_; }
  bool finishing() const { return finishing_; }
  // A watched write failed: the run hands out no more work.
  bool write_failed() const { return *write_failed_; }

  // A verification lease for `client` of up to max_items re-evaluations
  // (candidate bests first, then spot checks, oldest first), if any may go
  // to it.
  std::optional<protocol::WorkLease> issue_verification(std::int64_t client, std::size_t max_items,
                                                        Clock::time_point now);
  // A regular lease of up to max_items queued genomes.
  std::optional<protocol::WorkLease> issue(std::int64_t client, std::size_t max_items, Clock::time_point now);
  // A duplicate lease of stragglers (only once the queue is empty).
  std::optional<protocol::WorkLease> issue_duplicates(std::int64_t client, std::size_t max_items,
                                                      Clock::time_point now);
  bool heartbeat(std::uint64_t lease, std::int64_t client, Clock::time_point now);
  // Validates a batch against its lease and marks first results finished.
  BatchOutcome accept(std::int64_t client, const protocol::ResultBatch& batch, Clock::time_point now);
  // After the write of accept().record committed: tells the optimiser,
  // schedules verifications, advances the generation when it is complete.
  void on_recorded(const std::vector<store::EvaluationResult>& results);
  // After a record write failed: the genomes become issuable again.
  void on_record_failed(const std::vector<store::EvaluationResult>& results);
  // Reclaims expired leases (regular and side).
  void expire(Clock::time_point now);
  // A client was flagged: its results since its last passed check in this
  // run (store and optimiser) are discarded and evaluated again, rewinding
  // the run if some lie in earlier generations. `reader` sees what is
  // committed; results of the client still being written are reset by the
  // store's rewind, which is queued after them. With `at_load` (a run loaded
  // after the client was flagged: nothing in flight) nothing is written if
  // there is nothing to discard.
  void discard_client(std::int64_t client, store::StoreReader& reader, bool at_load = false);
  // Paused or cancelled: closes outstanding leases in the store.
  void shutdown();

  // Live statistics.
  std::int64_t take_result_count();
  std::size_t leases_outstanding() const;
  std::size_t clients_working() const;
  // Re-evaluations by a second or third client (candidate bests and spot
  // checks) and spot checks drawn, since the run was loaded.
  std::int64_t reevaluations() const { return reevaluations_; }
  std::int64_t spot_checks_drawn() const { return spot_checks_drawn_; }

 private:
  struct LeaseMeta {
    std::int64_t client = 0;
    int generation = 0;
    std::vector<std::uint64_t> items;  // sorted
    Clock::time_point issued;
    std::size_t remaining = 0;
    bool closed = false;  // completed or expired in the store
  };
  enum class SideKind { verification, duplicate };
  struct SideLease {
    std::int64_t client = 0;
    SideKind kind = SideKind::duplicate;
    Clock::time_point deadline;
    std::vector<std::uint64_t> items;  // sorted
  };
  struct Verification {
    int generation = 0;
    int index = 0;
    std::vector<double> genes;
    double claimed = 0;
    std::int64_t evaluator = 0;
    std::vector<std::pair<std::int64_t, double>> votes;  // (verifier, fitness)
    std::uint64_t side_lease = 0;  // while out
    // When the generation started waiting on it (unset until then), or when
    // it last came back without a verdict.
    Clock::time_point waiting_since;
    bool settled = false;
    bool verified = false;
    bool spot = false;      // drawn as a spot check: survives the generation advance
    bool released = false;  // a candidate best the advance stopped waiting for
  };

  RunCoordinator(store::Store& store, RunOptions options, RunHooks hooks);
  // Recovery at load. Leases outstanding when the previous server died are
  // re-created expired (their genomes queued first), so that their clients'
  // late results are still accepted.
  void recover_leases(const std::vector<store::LeaseRecord>& outstanding, Clock::time_point now);
  // A candidate best found before the restart and not verified yet waits
  // for its verification again.
  void recover_candidate_best(const store::ResumePoint& point);
  void start_generation();
  void reset_generation_tables();
  // Drops the lease bookkeeping of `generation` (its `population` items,
  // regular leases, straggler state and duplicate side leases).
  void forget_generation_work(int generation, std::size_t population);
  // Restores the optimiser saved at the start of its generation and tells
  // `results`, skipping the unverified ones of `skip_client` (0: none).
  store::Status adopt_generation(const std::vector<std::uint8_t>& state, const std::vector<store::StoredResult>& results,
                          std::int64_t skip_client);
  void rewind(int generation, std::int64_t client, store::StoreReader& reader);
  void draw_spot_check(int index, double fitness, std::int64_t client);
  bool spot_checks_pending() const;
  void enqueue_pending();
  // The completion of a write whose failure must not go unnoticed: it logs
  // the failure and stops this run's work (a lease, verdict or advance the
  // database does not have would be lost or contradicted after a restart).
  store::Store::Completion watch(std::string what) const;
  void tell(int index, double fitness, std::int64_t client);
  void consider_candidate(int index, double fitness, std::int64_t client);
  // A re-evaluation of individual `index` of the current generation, which
  // `evaluator` said scores `claimed`.
  Verification new_verification(int index, double claimed, std::int64_t evaluator) const;
  void try_advance();
  void vote(Verification& v, std::int64_t client, double fitness);
  Verification* find_verification(int generation, int index);
  void close_leases(std::vector<std::uint64_t> ids, const char* state);
  protocol::WorkLease make_lease(std::uint64_t id, std::vector<protocol::LeaseItem> items) const;
  std::string name() const { return "run " + std::to_string(run_); }
  void log(const std::string& line) const { if (hooks_.log) hooks_.log(line); }
  Clock::time_point now() const { return hooks_.now ? hooks_.now() : Clock::now(); }

  store::Store& store_;
  RunOptions options_;
  RunHooks hooks_;
  std::int64_t run_ = 0;
  std::uint64_t seed_ = 0;
  double spot_check_fraction_ = 0;
  std::string model_hash_;
  std::string model_text_;
  std::unique_ptr<opt::Optimizer> optimizer_;
  std::vector<std::uint8_t> generation_start_state_;  // optimiser at the start of the generation
  std::optional<double> best_before_generation_;
  std::vector<std::optional<double>> fitness_;  // told results of the current generation
  std::vector<std::int64_t> evaluator_;         // who returned each (0 unknown)
  std::vector<char> verified_;                  // reproduced by another client
  std::optional<std::pair<double, int>> running_best_;  // (fitness, index) in this generation
  sched::LeaseTable table_;
  std::unordered_map<std::uint64_t, LeaseMeta> leases_;  // regular leases of this generation
  std::vector<std::uint64_t> item_lease_;                // index -> last regular lease holding it
  std::map<std::uint64_t, SideLease> side_leases_;
  std::uint64_t next_side_id_ = 0;
  std::deque<std::pair<int, Clock::time_point>> issue_order_;  // (index, issued), for stragglers
  std::set<int> duplicated_;
  sched::StragglerPolicy straggler_;
  std::vector<Verification> verifications_;
  std::optional<std::pair<std::int64_t, std::string>> liar_;  // found by a vote, flagged after it
  bool advancing_ = false;
  bool finishing_ = false;
  Clock::time_point finish_waiting_since_{};  // the optimiser is done; spot checks still pending
  std::int64_t results_since_stats_ = 0;
  std::int64_t reevaluations_ = 0;
  std::int64_t spot_checks_drawn_ = 0;
  // Set on the io thread once a watched write failed; shared with the
  // completions, which may outlive the run.
  std::shared_ptr<bool> write_failed_ = std::make_shared<bool>(false);
};

}  // namespace strider::server
