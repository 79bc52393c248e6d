#pragma once
// The stateless simulator client: keeps one authenticated connection to the
// server (reconnecting with back-off), asks for leases so that every
// simulation thread stays busy without holding more than
// 2 x threads x batch genomes, fetches each model once by hash, heartbeats
// leases in progress, and keeps every result until the server acknowledges
// it as durable (docs/client.md, docs/protocol.md).
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include "client/backoff.hpp"
#include "client/client_options.hpp"
#include "client/connection.hpp"
#include "client/evaluator_pool.hpp"
#include "client/lease_book.hpp"
#include "client/model_cache.hpp"
#include "client/result_buffer.hpp"

namespace strider::client {

// One log line, without the "strider-client: " prefix; `error` lines are
// printed even with --quiet.
using LogSink = std::function<void(bool error, std::string_view line)>;
// Writes "strider-client: LINE" to stderr.
LogSink stderr_log(bool quiet);

// Exit statuses of strider-client.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitRefused = 3;

class Client {
 public:
  struct Stats {
    std::uint64_t connect_attempts = 0;
    std::uint64_t sessions = 0;           // authenticated connections
    std::uint64_t genomes_received = 0;
    std::uint64_t evaluations = 0;        // results produced (including error items)
    std::uint64_t results_acknowledged = 0;
    std::uint64_t results_rejected = 0;
    std::uint64_t model_requests = 0;
    std::size_t model_compilations = 0;
    double wall_s = 0;        // run() from start to return
    double evaluating_s = 0;  // summed over the evaluation threads
  };

  // handle_signals: SIGINT/SIGTERM stop the client (Goodbye, exit 0).
  Client(ClientOptions options, LogSink log, bool handle_signals = false);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  // Runs until stopped, finished (--max-evaluations, --exit-when-idle) or
  // refused; returns the exit status (kExitOk, kExitRefused). Call once.
  int run();
  // From any thread: send Goodbye and make run() return kExitOk.
  void request_stop();

  // After run(): counters, and the final error line (empty unless refused).
  Stats stats() const { return stats_; }
  const std::string& failure() const { return failure_; }

 private:
  using Clock = std::chrono::steady_clock;

  void connect();
  void on_ready(std::uint16_t version);
  void on_message(protocol::Message&& message);
  void on_closed(const CloseReason& reason);
  void on_lease(protocol::WorkLease&& lease);
  void on_model(const protocol::ModelData& data);
  void on_error(const protocol::Error& error);
  void submit(const std::shared_ptr<const CachedModel>& model, protocol::WorkLease&& lease);
  void fail_lease(const protocol::WorkLease& lease, const std::string& text);
  void record(EvaluationDone&& done);
  // Does whatever is due (results, heartbeats, work requests, exits) and
  // re-arms the service timer for the next thing due.
  void service();
  void arm_service(Clock::time_point at);
  void stop_gracefully(const std::string& why);
  void finish();
  void log(std::string_view line) const;
  void log_error(std::string_view line) const;

  ClientOptions options_;
  LogSink log_;
  boost::asio::io_context io_;
  boost::asio::steady_timer reconnect_timer_;
  boost::asio::steady_timer service_timer_;
  Clock::time_point service_at_ = Clock::time_point::max();
  std::optional<boost::asio::signal_set> signals_;
  Backoff backoff_;
  ModelCache models_;
  LeaseBook leases_;
  ResultBuffer results_;
  std::shared_ptr<Connection> connection_;
  bool ready_ = false;
  bool stopping_ = false;
  bool finished_ = false;
  int exit_code_ = kExitOk;
  std::string failure_;
  Stats stats_;
  std::uint64_t attempt_ = 0;  // connection attempts since the last session
  // Work requests.
  bool work_request_pending_ = false;
  Clock::time_point work_retry_at_{};
  // Leases waiting for their model, by model hash; hashes asked for on
  // this connection.
  std::map<std::string, std::vector<protocol::WorkLease>> waiting_for_model_;
  std::set<std::string> models_requested_;
  // Results: when unsent ones go out (coalescing a burst into one batch).
  Clock::time_point flush_at_ = Clock::time_point::max();
  Clock::time_point last_received_{};
  std::optional<Clock::time_point> idle_since_;
  // Last member: its threads post into io_, so it goes first.
  std::unique_ptr<EvaluatorPool> pool_;
};

}  // namespace strider::client
