#include "client/client.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>

#include <boost/asio/post.hpp>

#include "client/build_fingerprint.hpp"
#include "client/item_evaluator.hpp"

namespace strider::client {

namespace asio = boost::asio;
using boost::system::error_code;

namespace {

// Results of one lease arriving within this window travel in one batch.
constexpr auto kFlushDelay = std::chrono::milliseconds(20);
// The shortest pause after NoWork, whatever retry_after_ms says.
constexpr auto kMinNoWorkPause = std::chrono::milliseconds(100);
// The service timer wakes at least this often.
constexpr auto kMaxServiceSleep = std::chrono::seconds(1);
constexpr auto kGoodbyeTimeout = std::chrono::seconds(2);

// FNV-1a: a stable per-client seed for the back-off jitter, so clients
// started together spread their reconnects.
std::uint64_t seed_from(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::string seconds(std::chrono::milliseconds ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", static_cast<double>(ms.count()) / 1000.0);
  return buf;
}

}  // namespace

LogSink stderr_log(bool quiet) {
  return [quiet](bool error, std::string_view line) {
    if (quiet && !error) return;
    std::string text = "strider-client: ";
    text += line;
    text += '\n';
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::fflush(stderr);
  };
}

Client::Client(ClientOptions options, LogSink log, bool handle_signals)
    : options_(std::move(options)),
      log_(std::move(log)),
      reconnect_timer_(io_),
      service_timer_(io_),
      backoff_(BackoffParams{options_.backoff_initial, options_.backoff_max, 2.0, 0.25},
               seed_from(options_.client_id)) {
  if (handle_signals) {
    signals_.emplace(io_, SIGINT, SIGTERM);
    signals_->async_wait([this](const error_code& ec, int signal) {
      if (ec) return;
      stop_gracefully(signal == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)");
    });
  }
}

Client::~Client() { pool_.reset(); }

void Client::log(std::string_view line) const {
  if (log_) log_(false, line);
}

void Client::log_error(std::string_view line) const {
  if (log_) log_(true, line);
}

int Client::run() {
  EvaluatorPoolOptions pool_options;
  pool_options.threads = options_.threads;
  pool_options.eval_delay = options_.eval_delay;
  pool_options.corrupt_fitness = options_.corrupt_fitness;
  pool_options.abort_evaluations = options_.abort_evaluations;
  if (options_.eval_delay.count() > 0 || options_.corrupt_fitness || options_.abort_evaluations)
    log("test-only fault injection is on (--eval-delay-ms / --corrupt-fitness / --abort-evaluations)");
  pool_ = std::make_unique<EvaluatorPool>(pool_options, [this](EvaluationDone done) {
    asio::post(io_, [this, done = std::move(done)]() mutable { record(std::move(done)); });
  });
  const Clock::time_point started = Clock::now();
  idle_since_ = started;
  connect();
  io_.run();
  const std::chrono::duration<double> evaluating = pool_->busy();
  pool_.reset();  // drops queued jobs, waits for running ones
  stats_.model_compilations = models_.compilations();
  stats_.wall_s = std::chrono::duration<double>(Clock::now() - started).count();
  stats_.evaluating_s = evaluating.count();
  // How well the server kept this client busy (docs/client.md "Exit").
  char line[160];
  const double capacity_s = stats_.wall_s * static_cast<double>(options_.threads);
  std::snprintf(line, sizeof line, "evaluated %llu genomes; threads busy %.1f%% of %.1f s x %zu thread(s)",
                static_cast<unsigned long long>(stats_.evaluations),
                capacity_s > 0 ? 100.0 * stats_.evaluating_s / capacity_s : 0.0, stats_.wall_s, options_.threads);
  log(line);
  return exit_code_;
}

void Client::request_stop() {
  asio::post(io_, [this] { stop_gracefully("stop requested"); });
}

void Client::connect() {
  if (stopping_) return;
  ++attempt_;
  ++stats_.connect_attempts;
  HandshakeParams params;
  params.client_id = options_.client_id;
  params.token = options_.token;
  params.threads = static_cast<std::uint32_t>(options_.threads);
  params.build_fingerprint = build_fingerprint();
  params.connect_timeout = options_.connect_timeout;
  params.handshake_timeout = options_.handshake_timeout;
  Connection::Handlers handlers;
  handlers.on_ready = [this](std::uint16_t v) { on_ready(v); };
  handlers.on_message = [this](protocol::Message&& m) { on_message(std::move(m)); };
  handlers.on_closed = [this](const CloseReason& r) { on_closed(r); };
  connection_ = Connection::start(io_, options_.server, std::move(params), std::move(handlers));
}

void Client::on_ready(std::uint16_t version) {
  ready_ = true;
  ++stats_.sessions;
  backoff_.reset();
  attempt_ = 0;
  const auto now = Clock::now();
  last_received_ = now;
  log("connected to " + options_.server.str() + " as " + options_.client_id + " (protocol " +
      std::to_string(version) + ", " + std::to_string(options_.threads) + " threads)");
  // A new connection: everything unacknowledged goes again, the leases
  // still being evaluated are extended at once, missing models are asked for.
  results_.mark_all_unsent();
  flush_at_ = now;
  if (auto ids = leases_.take_heartbeats(now, true); !ids.empty())
    connection_->send(protocol::Heartbeat{std::move(ids)});
  for (const auto& [hash, leases] : waiting_for_model_) {
    models_requested_.insert(hash);
    ++stats_.model_requests;
    connection_->send(protocol::ModelRequest{hash});
  }
  service();
}

void Client::on_message(protocol::Message&& message) {
  last_received_ = Clock::now();
  if (auto* lease = std::get_if<protocol::WorkLease>(&message)) {
    work_request_pending_ = false;
    on_lease(std::move(*lease));
  } else if (const auto* no_work = std::get_if<protocol::NoWork>(&message)) {
    work_request_pending_ = false;
    work_retry_at_ = Clock::now() + std::max<Clock::duration>(
                                        std::chrono::milliseconds(no_work->retry_after_ms), kMinNoWorkPause);
  } else if (const auto* model = std::get_if<protocol::ModelData>(&message)) {
    on_model(*model);
  } else if (const auto* ack = std::get_if<protocol::ResultAck>(&message)) {
    stats_.results_acknowledged += results_.acknowledge(ack->lease_id, ack->individual_ids);
  } else if (const auto* reject = std::get_if<protocol::ResultReject>(&message)) {
    const std::size_t dropped = results_.reject(reject->lease_id);
    stats_.results_rejected += dropped;
    log_error("the server rejected results of lease " + std::to_string(reject->lease_id) + " (" +
              std::to_string(dropped) + " dropped): " + reject->reason);
  } else if (const auto* error = std::get_if<protocol::Error>(&message)) {
    on_error(*error);
  }
  service();
}

void Client::on_lease(protocol::WorkLease&& lease) {
  const auto now = Clock::now();
  stats_.genomes_received += lease.items.size();
  idle_since_.reset();
  if (!leases_.add(lease.lease_id, lease.model_hash, lease.items.size(),
                   std::chrono::milliseconds(lease.deadline_ms), now)) {
    log_error("ignored a second WorkLease with id " + std::to_string(lease.lease_id));
    return;
  }
  if (auto model = models_.find(lease.model_hash)) {
    submit(model, std::move(lease));
    return;
  }
  if (const Diagnostics* failure = models_.failure(lease.model_hash)) {
    fail_lease(lease, "model " + lease.model_hash + " does not load: " + failure->front().str());
    return;
  }
  const std::string hash = lease.model_hash;
  waiting_for_model_[hash].push_back(std::move(lease));
  if (models_requested_.insert(hash).second) {
    ++stats_.model_requests;
    connection_->send(protocol::ModelRequest{hash});
  }
}

void Client::on_model(const protocol::ModelData& data) {
  models_requested_.erase(data.model_hash);
  auto added = models_.add(data.model_hash, data.xml);
  const auto it = waiting_for_model_.find(data.model_hash);
  if (it == waiting_for_model_.end()) return;
  std::vector<protocol::WorkLease> leases = std::move(it->second);
  waiting_for_model_.erase(it);
  if (!added.ok()) {
    const std::string text = "model " + data.model_hash + " does not load: " + added.errors().front().str();
    log_error(text);
    for (const auto& lease : leases) fail_lease(lease, text);
    return;
  }
  for (auto& lease : leases) submit(added.value(), std::move(lease));
}

void Client::on_error(const protocol::Error& error) {
  log_error("server error " + std::to_string(static_cast<int>(error.code)) + ": " + error.text);
  if (error.code != protocol::ErrorCode::kUnknownModel) return;
  // The server does not have a model it leased us: nothing to evaluate on.
  for (const std::string& hash : models_requested_) {
    const auto it = waiting_for_model_.find(hash);
    if (it == waiting_for_model_.end()) continue;
    std::vector<protocol::WorkLease> leases = std::move(it->second);
    waiting_for_model_.erase(it);
    for (const auto& lease : leases)
      fail_lease(lease, "the server has no model " + hash + ": " + error.text);
  }
  models_requested_.clear();
}

void Client::submit(const std::shared_ptr<const CachedModel>& model, protocol::WorkLease&& lease) {
  std::vector<EvaluationJob> jobs;
  jobs.reserve(lease.items.size());
  for (auto& item : lease.items) jobs.push_back(EvaluationJob{model, lease.lease_id, std::move(item)});
  pool_->submit(std::move(jobs));
}

void Client::fail_lease(const protocol::WorkLease& lease, const std::string& text) {
  for (const auto& item : lease.items)
    record(EvaluationDone{lease.lease_id, lease.model_hash, error_item(item.individual_id, text)});
}

void Client::record(EvaluationDone&& done) {
  if (finished_) return;
  const auto now = Clock::now();
  ++stats_.evaluations;
  results_.add(done.lease_id, done.model_hash, std::move(done.result));
  // The lease's last result goes at once; others wait briefly for company.
  flush_at_ = leases_.genome_done(done.lease_id) ? now : std::min(flush_at_, now + kFlushDelay);
  service();
}

void Client::service() {
  if (finished_) return;
  const auto now = Clock::now();
  auto next = now + kMaxServiceSleep;
  if (ready_ && !stopping_) {
    // Results: unsent ones once the flush time comes, stale ones again.
    if (now >= flush_at_ || now >= results_.next_resend(options_.resend_after)) {
      for (auto& batch : results_.take_due(now, options_.resend_after, options_.max_batch))
        connection_->send(batch);
      flush_at_ = Clock::time_point::max();
    }
    if (results_.has_unsent()) next = std::min(next, flush_at_);
    next = std::min(next, results_.next_resend(options_.resend_after));
    // Heartbeats for leases in progress.
    std::vector<std::uint64_t> ids = leases_.take_heartbeats(now);
    while (!ids.empty()) {
      const std::size_t n = std::min<std::size_t>(ids.size(), protocol::kMaxHeartbeatLeases);
      connection_->send(protocol::Heartbeat{std::vector<std::uint64_t>(ids.begin(), ids.begin() + n)});
      ids.erase(ids.begin(), ids.begin() + n);
    }
    next = std::min(next, leases_.next_heartbeat());
    // Work: ask for the next lease while one batch per thread is still
    // queued, and never hold more than two.
    if (!work_request_pending_) {
      const std::uint64_t budget =
          options_.max_evaluations == 0
              ? UINT64_MAX
              : options_.max_evaluations - std::min(options_.max_evaluations, stats_.genomes_received);
      const std::uint32_t want =
          work_request_size(leases_.outstanding_genomes(), options_.threads, options_.batch, budget);
      if (want > 0) {
        if (now >= work_retry_at_) {
          connection_->send(protocol::WorkRequest{want});
          work_request_pending_ = true;
        } else {
          next = std::min(next, work_retry_at_);
        }
      }
    }
    // A server that stays silent while we wait for it is treated as gone.
    const bool waiting = work_request_pending_ || !models_requested_.empty() || results_.in_flight() > 0;
    if (waiting) {
      if (now - last_received_ >= options_.response_timeout) {
        connection_->abort();
        on_closed(CloseReason{CloseKind::kLost, "no answer from the server for " + seconds(options_.response_timeout)});
        return;
      }
      next = std::min(next, last_received_ + options_.response_timeout);
    }
  }
  // Exits that tests and batch jobs use.
  const bool idle = leases_.empty() && results_.empty() && waiting_for_model_.empty();
  if (!stopping_ && options_.max_evaluations > 0 && stats_.genomes_received >= options_.max_evaluations && idle) {
    stop_gracefully("evaluated " + std::to_string(stats_.evaluations) + " genomes (--max-evaluations)");
    return;
  }
  if (!stopping_ && options_.exit_when_idle.count() > 0) {
    if (!idle) {
      idle_since_.reset();
    } else {
      if (!idle_since_) idle_since_ = now;
      if (now - *idle_since_ >= options_.exit_when_idle) {
        stop_gracefully("idle for " + seconds(options_.exit_when_idle) + " (--exit-when-idle)");
        return;
      }
      next = std::min(next, *idle_since_ + options_.exit_when_idle);
    }
  }
  if (!stopping_) arm_service(std::max(next, now + std::chrono::milliseconds(1)));
}

void Client::arm_service(Clock::time_point at) {
  // A timer already due sooner serves; service() re-arms when it runs.
  if (at >= service_at_ && service_at_ > Clock::now()) return;
  service_at_ = at;
  service_timer_.expires_at(at);
  service_timer_.async_wait([this, at](const error_code& ec) {
    if (ec || at != service_at_) return;
    service_at_ = Clock::time_point::max();
    service();
  });
}

void Client::on_closed(const CloseReason& reason) {
  const bool was_ready = ready_;
  ready_ = false;
  connection_.reset();
  work_request_pending_ = false;
  models_requested_.clear();
  if (reason.kind == CloseKind::kRefused) {
    failure_ = "the server refused the token: " + reason.text;
    log_error(failure_);
    exit_code_ = kExitRefused;
    finish();
    return;
  }
  if (stopping_) {
    finish();
    return;
  }
  const auto delay = backoff_.next_delay();
  if (was_ready) {
    log_error("connection to " + options_.server.str() + " lost: " + reason.text + "; reconnecting in " + seconds(delay));
  } else {
    log_error("cannot reach " + options_.server.str() + " (attempt " + std::to_string(attempt_) + "): " +
              reason.text + "; retrying in " + seconds(delay));
  }
  reconnect_timer_.expires_after(delay);
  reconnect_timer_.async_wait([this](const error_code& ec) {
    if (!ec) connect();
  });
  service();  // idle and max-evaluation exits still apply while disconnected
}

void Client::stop_gracefully(const std::string& why) {
  if (stopping_ || finished_) return;
  stopping_ = true;
  log(why + "; saying goodbye");
  reconnect_timer_.cancel();
  service_timer_.cancel();
  if (connection_ && ready_) {
    // Finished evaluations are worth sending before we go.
    for (auto& batch : results_.take_due(Clock::now(), options_.resend_after, options_.max_batch))
      connection_->send(batch);
    connection_->close_gracefully(kGoodbyeTimeout, [this] { finish(); });
    return;
  }
  if (connection_) connection_->abort();
  finish();
}

void Client::finish() {
  if (finished_) return;
  finished_ = true;
  stopping_ = true;
  ready_ = false;
  reconnect_timer_.cancel();
  service_timer_.cancel();
  if (signals_) {
    error_code ignored;
    signals_->cancel(ignored);
  }
  if (connection_) connection_->abort();
  connection_.reset();
  io_.stop();
}

}  // namespace strider::client
