#pragma once
// Test harness for the GA server: a run created in a fresh database, the
// server in-process on its own io thread, and a scripted fake client that
// speaks the protocol over a blocking loopback socket (every read has a
// timeout, so no test can hang).

#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "common/core/sha256.hpp"
#include "common/objective/synthetic_objective.hpp"
#include "common/protocol/auth.hpp"
#include "common/protocol/message_codec.hpp"
#include "server/net/server.hpp"
#include "server/opt/genetic_algorithm.hpp"
#include "server/store/store.hpp"
#include "tests/store/run_setup.hpp"
#include "tests/support/message_socket.hpp"

namespace strider::server::testing {

inline opt::GaParams small_params(int population = 20, int generations = 5) {
  return store::testing::small_ga_params(population, generations, /*elite_count=*/2);
}

// Creates a synthetic-objective run; returns its id.
inline std::int64_t create_run(const std::string& path, const opt::GaParams& params, std::uint64_t seed,
                               const std::string& objective = "sphere",
                               double spot_check_fraction = store::kDefaultSpotCheckFraction) {
  auto store = std::move(store::Store::open(path)).value();
  auto ga = opt::GeneticAlgorithm::create(params, opt::synthetic_genome_bounds(), seed).value();
  store::RunInfo info = store::testing::objective_run("test", seed, params, objective);
  info.spot_check_fraction = spot_check_fraction;
  return store->create_run(info, ga).get().value();
}

// The same run without any server: the reference result.
inline opt::GeneticAlgorithm reference_run(const opt::GaParams& params, std::uint64_t seed,
                                           const std::string& objective = "sphere") {
  const auto f = opt::SyntheticObjective::by_name(objective).value();
  auto ga = opt::GeneticAlgorithm::create(params, opt::synthetic_genome_bounds(), seed).value();
  for (;;) {
    for (int i : ga.pending()) (void)ga.tell(i, f.fitness(ga.ask()[static_cast<std::size_t>(i)].genes));
    if (ga.done()) return ga;
    (void)ga.advance();
  }
}

class LogCapture {
 public:
  LogSink sink() {
    return [this](std::string_view line) {
      std::lock_guard lock(mutex_);
      lines_.emplace_back(line);
    };
  }
  bool contains(const std::string& text) const {
    std::lock_guard lock(mutex_);
    for (const auto& l : lines_)
      if (l.find(text) != std::string::npos) return true;
    return false;
  }
  std::string all() const {
    std::lock_guard lock(mutex_);
    std::string out;
    for (const auto& l : lines_) out += l + "\n";
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
};

inline ServerOptions test_options() {
  ServerOptions o;
  o.coordinator.tick = std::chrono::milliseconds(50);
  o.coordinator.poll = std::chrono::milliseconds(100);
  o.coordinator.park_limit = std::chrono::milliseconds(200);
  o.coordinator.retry_after_ms = 20;
  o.coordinator.run.lease_duration = std::chrono::milliseconds(5000);
  // A lone client's spot checks hold the run's end this long.
  o.coordinator.run.verification_wait = std::chrono::milliseconds(1000);
  return o;
}

// Store + server on an io thread. Destruction stops everything.
class InProcessServer {
 public:
  InProcessServer(const std::string& path, ServerOptions options = test_options()) {
    store_ = std::move(store::Store::open(path)).value();
    auto server = Server::create(io_, *store_, options, log.sink());
    if (!server.ok()) {
      error = server.errors()[0].str();
      return;
    }
    server_ = std::move(server).value();
    port = server_->port();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~InProcessServer() { halt(); }
  // Graceful stop, as on SIGTERM.
  void stop() {
    if (!server_) return;
    boost::asio::post(io_, [this] { server_->stop(); });
    if (thread_.joinable()) thread_.join();
    server_.reset();
    store_.reset();
  }
  // Abrupt stop: the io thread ends wherever it is.
  void halt() {
    io_.stop();
    if (thread_.joinable()) thread_.join();
    server_.reset();
    store_.reset();
  }
  // Runs fn on the io thread and waits for it.
  template <class F>
  auto on_io(F fn) {
    std::promise<decltype(fn())> p;
    boost::asio::post(io_, [&] { p.set_value(fn()); });
    return p.get_future().get();
  }
  Server& server() { return *server_; }

  LogCapture log;
  std::string error;
  unsigned short port = 0;

 private:
  boost::asio::io_context io_;
  std::unique_ptr<store::Store> store_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
};

// A scripted client (tests/support/message_socket.hpp) with a timeout on
// every wait.
class FakeClient {
 public:
  explicit FakeClient(unsigned short port, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000))
      : socket_(io_), timeout_(timeout) {
    connected = socket_.connect(port);
  }

  void send_raw(const std::vector<std::uint8_t>& bytes) { socket_.send_raw(bytes); }
  template <class M>
  void send(const M& m) {
    socket_.send(m, version);
  }
  // The next message, or nothing on timeout or close.
  std::optional<protocol::Message> receive() { return socket_.read(timeout_); }
  template <class M>
  std::optional<M> receive_as() {
    auto m = receive();
    if (!m || !std::holds_alternative<M>(*m)) {
      last_unexpected = m ? std::string(protocol::message_type_name(protocol::message_type(*m))) : "nothing";
      if (m && std::holds_alternative<protocol::Error>(*m)) last_unexpected += ": " + std::get<protocol::Error>(*m).text;
      return std::nullopt;
    }
    return std::get<M>(*m);
  }
  // True when the server closed the connection within the timeout.
  bool closed_by_server() { return socket_.wait_for_close(timeout_); }

  // Hello .. AuthResult; returns the AuthResult (or nothing).
  std::optional<protocol::AuthResult> handshake(const std::string& token = "", const std::string& id = "fake-1") {
    send(protocol::Hello{{protocol::kProtocolVersion}, id, 1, "test build"});
    auto challenge = receive_as<protocol::Challenge>();
    if (!challenge) return std::nullopt;
    version = challenge->protocol_version;
    socket_.set_versions(version, version);
    const auto nonce = protocol::make_nonce().value();
    send(protocol::AuthResponse{nonce, protocol::compute_auth_mac(token, challenge->server_nonce, nonce, id)});
    return receive_as<protocol::AuthResult>();
  }

  // WorkRequest until a WorkLease arrives (NoWork: ask again), up to `tries`.
  std::optional<protocol::WorkLease> lease(std::uint32_t max = 4, int tries = 100) {
    for (int k = 0; k < tries; ++k) {
      send(protocol::WorkRequest{max});
      auto m = receive();
      if (!m) return std::nullopt;
      if (auto* l = std::get_if<protocol::WorkLease>(&*m)) return *l;
      if (!std::holds_alternative<protocol::NoWork>(*m)) return std::nullopt;
    }
    return std::nullopt;
  }

  static protocol::ResultBatch evaluate(const protocol::WorkLease& lease, double lie = 0.0) {
    const std::string name = "sphere";
    const auto f = opt::SyntheticObjective::by_name(name).value();
    protocol::ResultBatch b;
    b.lease_id = lease.lease_id;
    b.model_hash = lease.model_hash;
    for (const auto& item : lease.items) {
      protocol::ResultItem r;
      r.individual_id = item.individual_id;
      r.fitness = f.fitness(item.genome) + lie;
      b.items.push_back(r);
    }
    return b;
  }

  // Serves until should_stop() or the server goes away; returns leases done.
  // Each acknowledged individual id is added to `acked` (if given).
  int work(const std::function<bool()>& should_stop, double lie = 0.0, std::uint32_t max = 4,
           std::set<std::uint64_t>* acked = nullptr) {
    int leases = 0;
    while (!should_stop()) {
      send(protocol::WorkRequest{max});
      auto m = receive();
      if (!m) return leases;
      if (std::holds_alternative<protocol::NoWork>(*m)) continue;
      auto* l = std::get_if<protocol::WorkLease>(&*m);
      if (!l) return leases;
      if (l->model_hash != sha256_hex("objective:sphere")) return leases;
      send(evaluate(*l, lie));
      auto ack = receive();
      if (!ack) return leases;
      if (auto* a = std::get_if<protocol::ResultAck>(&*ack)) {
        if (acked) acked->insert(a->individual_ids.begin(), a->individual_ids.end());
      } else if (!std::holds_alternative<protocol::ResultReject>(*ack)) {
        return leases;
      }
      ++leases;
    }
    return leases;
  }

  bool connected = false;
  std::uint16_t version = protocol::kHandshakeVersion;
  std::string last_unexpected;

 private:
  boost::asio::io_context io_;
  strider::testing::MessageSocket socket_;
  std::chrono::milliseconds timeout_;
};

// Polls `condition` every 10 ms for up to `limit`.
inline bool eventually(const std::function<bool()>& condition,
                       std::chrono::milliseconds limit = std::chrono::milliseconds(20000)) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

inline store::RunState run_state(const std::string& path, std::int64_t run) {
  auto reader = std::move(store::StoreReader::open(path)).value();
  return reader->run_status(run).value().state;
}

}  // namespace strider::server::testing
