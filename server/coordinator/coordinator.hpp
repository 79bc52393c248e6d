#pragma once
// The server's coordinator: every active run of the database, the connected
// clients, and the routing of their messages to runs. Runs on the io thread
// only (one thread runs all networking and coordination: simple and
// deterministic); the store's writer thread commits, and its completions
// only post back to the io thread.
//
// Once a tick (1 s by default) it expires leases, answers WorkRequests held
// too long with NoWork, polls the database for runs created, paused,
// resumed or cancelled (by `strider run ...` in another process) and writes
// the live statistics that `strider status` shows.
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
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

#include "server/coordinator/client_link.hpp"
#include "server/coordinator/live_board.hpp"
#include "server/coordinator/plan_retry.hpp"
#include "server/coordinator/run_coordinator.hpp"
#include "server/store/store.hpp"

namespace strider::server {

struct CoordinatorOptions {
  RunOptions run;
  std::chrono::milliseconds tick{1000};        // lease expiry and watchdog granularity
  std::chrono::milliseconds poll{1000};        // database poll for run state changes
  std::chrono::milliseconds stats{1000};       // live statistics write
  std::chrono::milliseconds park_limit{2000};  // a WorkRequest waits this long for work, then NoWork
  std::uint32_t retry_after_ms = 500;          // in NoWork
  // If set, every statistics tick also publishes the live figures here
  // (the dashboard reads them from its own thread).
  std::shared_ptr<LiveBoard> live_board;
  // The coordinator's clock, and every run's (RunHooks::now): the steady
  // clock when unset. A test sets it to decide lease, park and verification
  // deadlines itself; the tick timer still fires on real time.
  std::function<Clock::time_point()> now;
};

class Coordinator : public std::enable_shared_from_this<Coordinator> {
 public:
  static std::shared_ptr<Coordinator> create(boost::asio::io_context& io, store::Store& store,
                                             CoordinatorOptions options, LogSink log);
  // Loads the flagged clients and every active (pending or running) run,
  // then starts the tick. Fails only if the database cannot be read.
  Result<std::size_t> start();
  // Stops the tick and drops every run (their leases stay outstanding in the
  // store, for the next server to recover).
  void stop();
  // Shutdown has begun: no more leases (WorkRequests get NoWork); results
  // are still accepted and acknowledged until stop().
  void drain();
  // The address written into the server heartbeat row.
  void set_listen(std::string listen) { listen_ = std::move(listen); }

  // Why a client is flagged, or nothing.
  std::optional<std::string> flag_reason(std::int64_t client) const;
  void attach(const LinkPtr& link);   // after a successful handshake
  void detach(const ClientLink& link);
  void on_work_request(const LinkPtr& link, const protocol::WorkRequest& request);
  void on_heartbeat(const LinkPtr& link, const protocol::Heartbeat& heartbeat);
  void on_result_batch(const LinkPtr& link, const protocol::ResultBatch& batch);
  void on_model_request(const LinkPtr& link, const protocol::ModelRequest& request);
  // Marks a client untrustworthy (store + memory), closes its connections
  // and has every run evaluate again its results since its last passed
  // check (RunCoordinator::discard_client).
  void flag(std::int64_t client, const std::string& reason);

  std::size_t clients_connected() const { return links_.size(); }
  std::size_t active_runs() const { return runs_.size(); }
  // Generation of an active run (tests, logs).
  std::optional<int> run_generation(std::int64_t run) const;

 private:
  struct Parked {
    std::weak_ptr<ClientLink> link;
    std::size_t max_items = 1;
    Clock::time_point since;
  };
  Coordinator(boost::asio::io_context& io, store::Store& store, CoordinatorOptions options, LogSink log);
  RunHooks hooks();
  void schedule_tick();
  void tick();
  void poll_runs();
  // Starts the next round of every running campaign whose open round's run
  // is done (also after a restart: the advance is idempotent).
  void poll_campaigns();
  void load_run(std::int64_t run);
  void write_stats(Clock::time_point now);
  void publish_live(const store::ServerHeartbeat& heartbeat, double elapsed_s);
  bool try_issue(const LinkPtr& link, std::size_t max_items, Clock::time_point now);
  void wake_parked();
  void serve_parked();
  void post(std::function<void()> fn);
  void log(const std::string& line) const { if (log_) log_(line); }
  Clock::time_point now() const { return options_.now ? options_.now() : Clock::now(); }

  boost::asio::io_context& io_;
  store::Store& store_;
  CoordinatorOptions options_;
  LogSink log_;
  std::unique_ptr<store::StoreReader> reader_;
  boost::asio::steady_timer timer_;
  bool running_ = false;
  bool draining_ = false;
  std::string listen_;
  std::int64_t started_ms_ = 0;
  std::map<std::int64_t, std::unique_ptr<RunCoordinator>> runs_;
  std::set<std::int64_t> dropped_;  // runs paused, cancelled or finished while this server ran
  std::set<std::int64_t> campaigns_advancing_;  // advance (or pause) written, not yet committed
  PlanRetry plan_retry_;  // campaigns whose plan failed on a database read
  std::int64_t round_robin_ = 0;    // last run served
  std::unordered_map<std::int64_t, std::string> flagged_;
  ClientTrust trust_;  // spot-check rates, shared by every run
  std::unordered_map<const ClientLink*, std::weak_ptr<ClientLink>> links_;
  std::unordered_map<std::int64_t, int> connected_;  // client id -> open connections
  // Per client: results accepted since start, and at the last statistics tick.
  std::unordered_map<std::int64_t, std::int64_t> client_results_, client_results_at_tick_;
  std::unordered_map<std::string, std::string> models_;  // hash -> text
  std::deque<Parked> parked_;
  bool serve_posted_ = false;
  Clock::time_point last_poll_{}, last_stats_{};
};

}  // namespace strider::server
