// strider-bench-coordinator: throughput of a real strider-server process
// (persistence on, a temporary database) under N fake clients that answer
// every lease after T ms. The clients live in this process on one Asio
// thread and speak the protocol through common/protocol; they evaluate the
// sphere objective for real (so verification passes) and model `threads`
// evaluation slots each, asking for the next lease while the current one is
// being "evaluated", like strider-client does.
//
// Measured over a steady window after a warm-up: acknowledged evaluations/s
// (a result counts once the server's ResultAck names it, i.e. once it is
// durable), the most concurrent authenticated connections that were served a
// lease, and the CPU time the server used. Prints "name: value" lines.
//
// usage: strider-bench-coordinator [--clients N] [--eval-ms T] [--seconds S] [--warmup S]
//          [--threads K] [--batch B] [--population P] [--spot-check-fraction F] [--server PATH]
//          [--keep-db]
#include <sys/resource.h>
#include <unistd.h>

#include <utility>  // before Asio: its awaitable.hpp uses std::exchange
#include <boost/asio.hpp>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "common/flags/flag_parser.hpp"
#include "common/protocol/auth.hpp"
#include "common/protocol/frame_decoder.hpp"
#include "common/protocol/message_codec.hpp"
#include "common/objective/synthetic_objective.hpp"
#include "server/opt/genetic_algorithm.hpp"
#include "server/store/store.hpp"
#include "tests/support/child_process.hpp"

namespace {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using namespace strider;

struct Options {
  int clients = 8;
  int eval_ms = 0;
  double seconds = 10;
  double warmup_s = 3;
  int threads = 1;  // evaluation slots per fake client
  int batch = 4;    // genomes per slot per WorkRequest
  // 0: max(1000, 8 x clients x threads x batch), so that every slot has work
  // in every generation and the generation barrier costs little.
  int population = 0;
  std::string server = STRIDER_SERVER_BIN;
  bool keep_db = false;
  double spot_check_fraction = store::kDefaultSpotCheckFraction;  // the run's
};

struct Counters {
  std::uint64_t acknowledged = 0;
  std::uint64_t results_sent = 0;
  std::uint64_t leases = 0;
  std::uint64_t no_work = 0;
  std::uint64_t rejects = 0;
  std::uint64_t errors = 0;
  std::uint64_t connect_failures = 0;
  int authenticated = 0;    // now
  int served = 0;           // authenticated and given at least one lease, now
  int max_served = 0;
  int max_authenticated = 0;
  std::string first_error;
  bool stopping = false;  // the window is over: connection errors are ours
};

class FakeClient : public std::enable_shared_from_this<FakeClient> {
 public:
  FakeClient(asio::io_context& io, tcp::endpoint server, int id, const Options& options, Counters& counters,
             const opt::SyntheticObjective& objective)
      : socket_(io), timer_(io), server_(server), id_("bench-" + std::to_string(id)), options_(options),
        counters_(counters), objective_(objective) {}

  void start(std::function<void()> on_ready) {
    on_ready_ = std::move(on_ready);
    auto self = shared_from_this();
    socket_.async_connect(server_, [self](const boost::system::error_code& ec) {
      if (ec) {
        ++self->counters_.connect_failures;
        self->note_error("connect: " + ec.message());
        self->ready();
        return;
      }
      self->socket_.set_option(tcp::no_delay(true));
      self->send(protocol::Hello{{protocol::kProtocolVersion}, self->id_,
                                 static_cast<std::uint32_t>(self->options_.threads), "strider-bench-coordinator"});
      self->read_more();
    });
  }
  void close() {
    boost::system::error_code ec;
    timer_.cancel();
    socket_.close(ec);
  }

 private:
  void ready() {
    if (on_ready_) {
      auto f = std::move(on_ready_);
      on_ready_ = nullptr;
      f();
    }
  }
  void note_error(const std::string& text) {
    if (!counters_.stopping && counters_.first_error.empty()) counters_.first_error = id_ + ": " + text;
  }
  void lost(const std::string& why) {
    if (closed_) return;
    closed_ = true;
    if (authenticated_) --counters_.authenticated;
    if (served_) --counters_.served;
    note_error(why);
    ready();
    close();
  }

  template <class M>
  void send(const M& m) {
    protocol::encode_frame(m, collecting_, version_);
    write_more();
  }
  void write_more() {
    if (writing_now_ || collecting_.empty() || closed_) return;
    std::swap(writing_, collecting_);
    collecting_.clear();
    writing_now_ = true;
    auto self = shared_from_this();
    asio::async_write(socket_, asio::buffer(writing_), [self](const boost::system::error_code& ec, std::size_t) {
      self->writing_now_ = false;
      self->writing_.clear();
      if (ec) return self->lost("write: " + ec.message());
      self->write_more();
    });
  }
  void read_more() {
    auto self = shared_from_this();
    socket_.async_read_some(asio::buffer(input_), [self](const boost::system::error_code& ec, std::size_t n) {
      if (ec) return self->lost("read: " + ec.message());
      std::span<const std::uint8_t> bytes(self->input_.data(), n);
      while (!bytes.empty() && !self->closed_) {
        bytes = bytes.subspan(self->decoder_.feed(bytes));
        if (self->decoder_.failed()) return self->lost("decode: " + self->decoder_.error()->str());
        if (auto f = self->decoder_.frame()) {
          auto m = protocol::decode_message(*f);
          if (!m.ok()) return self->lost("decode: " + m.errors().front().str());
          self->handle(m.value());
        }
      }
      if (!self->closed_) self->read_more();
    });
  }

  void handle(const protocol::Message& m) {
    if (auto* c = std::get_if<protocol::Challenge>(&m)) {
      version_ = c->protocol_version;
      decoder_.set_versions(version_, version_);
      const auto nonce = protocol::make_nonce().value();
      send(protocol::AuthResponse{nonce, protocol::compute_auth_mac("", c->server_nonce, nonce, id_)});
    } else if (auto* a = std::get_if<protocol::AuthResult>(&m)) {
      if (!a->ok) return lost("refused: " + a->reason);
      authenticated_ = true;
      counters_.max_authenticated = std::max(counters_.max_authenticated, ++counters_.authenticated);
      ready();
      request();
    } else if (auto* l = std::get_if<protocol::WorkLease>(&m)) {
      request_out_ = false;
      ++counters_.leases;
      if (!served_) {
        served_ = true;
        counters_.max_served = std::max(counters_.max_served, ++counters_.served);
      }
      queue_.push_back(*l);
      maybe_request();
      maybe_evaluate();
    } else if (auto* w = std::get_if<protocol::NoWork>(&m)) {
      request_out_ = false;
      ++counters_.no_work;
      retry_timer_wait(std::max<std::uint32_t>(w->retry_after_ms, 10));
    } else if (auto* ack = std::get_if<protocol::ResultAck>(&m)) {
      counters_.acknowledged += ack->individual_ids.size();
    } else if (std::holds_alternative<protocol::ResultReject>(m)) {
      ++counters_.rejects;
      note_error("ResultReject: " + std::get<protocol::ResultReject>(m).reason);
    } else if (auto* e = std::get_if<protocol::Error>(&m)) {
      ++counters_.errors;
      lost("Error " + std::to_string(static_cast<int>(e->code)) + ": " + e->text);
    }
  }
  void retry_timer_wait(std::uint32_t ms) {
    auto t = std::make_shared<asio::steady_timer>(socket_.get_executor(), std::chrono::milliseconds(ms));
    auto self = shared_from_this();
    t->async_wait([self, t](const boost::system::error_code& ec) {
      if (!ec && !self->closed_) self->maybe_request();
    });
  }
  void request() {
    if (request_out_ || closed_) return;
    request_out_ = true;
    send(protocol::WorkRequest{static_cast<std::uint32_t>(options_.threads * options_.batch)});
  }
  // Ask for the next lease while at most one is waiting: the slots never
  // wait for a round trip.
  void maybe_request() {
    if (queue_.size() + (evaluating_ ? 1 : 0) <= 1) request();
  }
  void maybe_evaluate() {
    if (evaluating_ || queue_.empty() || closed_) return;
    evaluating_ = true;
    const auto& lease = queue_.front();
    const std::size_t rounds = (lease.items.size() + options_.threads - 1) / options_.threads;
    auto self = shared_from_this();
    if (options_.eval_ms == 0) {
      asio::post(socket_.get_executor(), [self] { self->finish_lease(); });
    } else {
      timer_.expires_after(std::chrono::milliseconds(options_.eval_ms * static_cast<long>(rounds)));
      timer_.async_wait([self](const boost::system::error_code& ec) {
        if (!ec) self->finish_lease();
      });
    }
  }
  void finish_lease() {
    if (closed_) return;
    protocol::WorkLease lease = std::move(queue_.front());
    queue_.pop_front();
    evaluating_ = false;
    protocol::ResultBatch b{lease.lease_id, lease.model_hash, {}};
    b.items.reserve(lease.items.size());
    for (const auto& item : lease.items) {
      protocol::ResultItem r;
      r.individual_id = item.individual_id;
      r.fitness = objective_.fitness(item.genome);
      b.items.push_back(r);
    }
    counters_.results_sent += b.items.size();
    send(b);
    maybe_request();
    maybe_evaluate();
  }

  tcp::socket socket_;
  asio::steady_timer timer_;
  tcp::endpoint server_;
  std::string id_;
  const Options& options_;
  Counters& counters_;
  const opt::SyntheticObjective& objective_;
  std::function<void()> on_ready_;
  std::array<std::uint8_t, 16384> input_{};
  protocol::FrameDecoder decoder_;
  std::uint16_t version_ = protocol::kHandshakeVersion;
  std::vector<std::uint8_t> collecting_, writing_;
  bool writing_now_ = false;
  bool closed_ = false;
  bool authenticated_ = false;
  bool served_ = false;
  bool request_out_ = false;
  bool evaluating_ = false;
  std::deque<protocol::WorkLease> queue_;
};

constexpr const char* kUsage =
    "usage: strider-bench-coordinator [--clients N] [--eval-ms T] [--seconds S] [--warmup S] "
    "[--threads K] [--batch B] [--population P] [--spot-check-fraction F] [--server PATH] [--keep-db]\n";

// Reads the options into o; a message naming the flag at fault if they are
// wrong. --help prints the usage and exits.
std::optional<std::string> parse_args(int argc, char** argv, Options& o) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const flags::ParsedFlags a = flags::parse_flags(
      args, {{"--clients", "--eval-ms", "--seconds", "--warmup", "--threads", "--batch", "--population", "--server",
              "--spot-check-fraction"},
             {"--keep-db", "--help", "-h"},
             {}});
  if (a.has("--help") || a.has("-h")) {
    std::printf("%s", kUsage);
    std::exit(0);
  }
  if (const auto p = a.first_problem()) return flags::describe_problem(*p);
  o.keep_db = a.has("--keep-db");
  std::optional<std::string> bad;
  const auto number = [&](const std::string& flag, auto& out) {
    const auto v = a.value(flag);
    if (!v || bad) return;
    std::istringstream in(*v);
    if (!(in >> out) || !in.eof()) bad = flag + " '" + *v + "' is not a number";
  };
  number("--clients", o.clients);
  number("--eval-ms", o.eval_ms);
  number("--seconds", o.seconds);
  number("--warmup", o.warmup_s);
  number("--threads", o.threads);
  number("--batch", o.batch);
  number("--population", o.population);
  number("--spot-check-fraction", o.spot_check_fraction);
  o.server = a.value("--server").value_or(o.server);
  if (bad) return bad;
  if (o.clients < 1) return "--clients must be at least 1";
  if (o.eval_ms < 0) return "--eval-ms must be >= 0";
  if (o.seconds <= 0) return "--seconds must be > 0";
  if (o.threads < 1) return "--threads must be at least 1";
  if (o.batch < 1) return "--batch must be at least 1";
  if (o.population != 0 && o.population < 4) return "--population must be 0 or at least 4";
  if (!(o.spot_check_fraction >= 0 && o.spot_check_fraction <= 1)) return "--spot-check-fraction must be in [0, 1]";
  return std::nullopt;
}

// utime + stime of a process, in seconds.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream rest(s.substr(close + 2));
  std::string field;
  double ut = 0, st = 0;
  for (int k = 3; k <= 15 && rest >> field; ++k) {
    if (k == 14) ut = std::atof(field.c_str());
    if (k == 15) st = std::atof(field.c_str());
  }
  return (ut + st) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const auto problem = parse_args(argc, argv, o)) {
    std::fprintf(stderr, "strider-bench-coordinator: %s\n%s", problem->c_str(), kUsage);
    return 2;
  }
  if (o.population == 0) o.population = std::max(1000, 8 * o.clients * o.threads * o.batch);
  rlimit nofile{};
  if (::getrlimit(RLIMIT_NOFILE, &nofile) == 0) {
    nofile.rlim_cur = nofile.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &nofile);
  }

  // The database: one synthetic run far too big to finish in the window.
  char tmpl[] = "/tmp/strider-bench-coordinator-XXXXXX";
  if (!::mkdtemp(tmpl)) return 1;
  const std::string dir = tmpl;
  const std::string db = dir + "/bench.db";
  {
    auto store = store::Store::open(db);
    if (!store.ok()) {
      std::fprintf(stderr, "%s\n", to_string(store.errors()).c_str());
      return 1;
    }
    opt::GaParams p;
    p.population_size = o.population;
    p.max_generations = 100000;
    p.stall_generations = 0;
    auto ga = opt::GeneticAlgorithm::create(p, opt::synthetic_genome_bounds(), 1);
    store::RunInfo info;
    info.name = "bench";
    info.objective = "sphere";
    info.seed = 1;
    info.ga_params = p.to_text();
    info.spot_check_fraction = o.spot_check_fraction;
    if (!ga.ok() || !store.value()->create_run(info, ga.value()).get().ok()) {
      std::fprintf(stderr, "cannot create the run\n");
      return 1;
    }
  }

  // The server, in its own process group, output to a log file
  // (tests/support/child_process.hpp: killed with us, whatever happens).
  const std::string log = dir + "/server.log";
  std::string spawn_error;
  auto server = testing::ChildProcess::spawn({o.server, "--db", db, "--listen", "127.0.0.1:0"}, {log, "", ""},
                                             &spawn_error);
  if (!server) {
    std::fprintf(stderr, "%s\n", spawn_error.c_str());
    return 1;
  }
  auto stop_server = [&] { server->stop(std::chrono::seconds(5)); };
  unsigned short port = 0;
  for (int k = 0; k < 1000 && port == 0; ++k) {
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("listening on 127.0.0.1:", 0) == 0) port = static_cast<unsigned short>(std::atoi(line.c_str() + 23));
    if (port == 0) ::usleep(10000);
  }
  if (port == 0) {
    std::fprintf(stderr, "strider-server did not start; log %s\n", log.c_str());
    stop_server();
    return 1;
  }

  asio::io_context io;
  Counters counters;
  const auto objective = opt::SyntheticObjective::by_name("sphere").value();
  const tcp::endpoint endpoint(asio::ip::make_address("127.0.0.1"), port);
  std::vector<std::shared_ptr<FakeClient>> clients;
  // Connect in waves of at most 200 handshakes in flight (a burst of
  // thousands would only measure the listen backlog).
  int next = 0, in_flight = 0;
  std::function<void()> launch = [&] {
    while (next < o.clients && in_flight < 200) {
      auto c = std::make_shared<FakeClient>(io, endpoint, next++, o, counters, objective);
      clients.push_back(c);
      ++in_flight;
      c->start([&] {
        --in_flight;
        asio::post(io, launch);
      });
    }
  };
  const auto t_start = Clock::now();
  asio::post(io, launch);

  // Samples on the io thread: at the end of the warm-up and of the window.
  std::uint64_t ack0 = 0, sent0 = 0;
  double server_cpu0 = 0, self_cpu0 = 0;
  double connect_s = 0;
  Clock::time_point t0;
  asio::steady_timer sampler(io);
  std::function<void()> wait_connected = [&] {
    if (next >= o.clients && in_flight == 0) {
      connect_s = std::chrono::duration<double>(Clock::now() - t_start).count();
      sampler.expires_after(std::chrono::milliseconds(static_cast<long>(o.warmup_s * 1000)));
      sampler.async_wait([&](const boost::system::error_code&) {
        ack0 = counters.acknowledged;
        sent0 = counters.results_sent;
        server_cpu0 = cpu_seconds(server->pid());
        self_cpu0 = cpu_seconds(::getpid());
        t0 = Clock::now();
        sampler.expires_after(std::chrono::milliseconds(static_cast<long>(o.seconds * 1000)));
        sampler.async_wait([&](const boost::system::error_code&) {
          counters.stopping = true;
          for (auto& c : clients) c->close();
          io.stop();
        });
      });
      return;
    }
    sampler.expires_after(std::chrono::milliseconds(20));
    sampler.async_wait([&](const boost::system::error_code&) { wait_connected(); });
  };
  asio::post(io, wait_connected);
  // Hard bound: connecting may never finish if the server is stuck.
  asio::steady_timer guard(io, std::chrono::milliseconds(static_cast<long>((o.warmup_s + o.seconds + 120) * 1000)));
  guard.async_wait([&](const boost::system::error_code& ec) {
    if (!ec) {
      std::fprintf(stderr, "timed out\n");
      io.stop();
    }
  });
  io.run();
  const double window = std::chrono::duration<double>(Clock::now() - t0).count();
  const double server_cpu = cpu_seconds(server->pid()) - server_cpu0;
  const double self_cpu = cpu_seconds(::getpid()) - self_cpu0;
  const std::uint64_t acked = counters.acknowledged - ack0;
  const std::uint64_t sent = counters.results_sent - sent0;
  clients.clear();
  stop_server();

  int generation = -1;
  if (auto reader = store::StoreReader::open(db); reader.ok())
    if (auto s = reader.value()->run_status(1); s.ok()) generation = s.value().generation;

  const double rate = window > 0 ? static_cast<double>(acked) / window : 0;
  std::printf("clients: %d\n", o.clients);
  std::printf("eval_ms: %d\n", o.eval_ms);
  std::printf("threads_per_client: %d\n", o.threads);
  std::printf("genomes_per_request: %d\n", o.threads * o.batch);
  std::printf("population: %d\n", o.population);
  std::printf("connect_s: %.3f\n", connect_s);
  std::printf("window_s: %.3f\n", window);
  std::printf("evaluations_acknowledged: %llu\n", static_cast<unsigned long long>(acked));
  std::printf("evaluations_per_s: %.1f\n", rate);
  std::printf("results_sent_per_s: %.1f\n", window > 0 ? static_cast<double>(sent) / window : 0);
  if (o.eval_ms > 0) {
    const double ideal = static_cast<double>(o.clients) * o.threads * 1000.0 / o.eval_ms;
    std::printf("ideal_evaluations_per_s: %.1f\n", ideal);
    std::printf("ratio_of_ideal: %.4f\n", rate / ideal);
  }
  std::printf("max_clients: %d\n", counters.max_served);
  std::printf("max_authenticated: %d\n", counters.max_authenticated);
  std::printf("connect_failures: %llu\n", static_cast<unsigned long long>(counters.connect_failures));
  std::printf("total_acknowledged: %llu\n", static_cast<unsigned long long>(counters.acknowledged));
  std::printf("total_results_sent: %llu\n", static_cast<unsigned long long>(counters.results_sent));
  std::printf("leases: %llu\n", static_cast<unsigned long long>(counters.leases));
  std::printf("no_work: %llu\n", static_cast<unsigned long long>(counters.no_work));
  std::printf("rejects: %llu\n", static_cast<unsigned long long>(counters.rejects));
  std::printf("errors: %llu\n", static_cast<unsigned long long>(counters.errors));
  std::printf("final_generation: %d\n", generation);
  std::printf("server_cpu_s_per_window_s: %.3f\n", window > 0 ? server_cpu / window : 0);
  std::printf("bench_cpu_s_per_window_s: %.3f\n", window > 0 ? self_cpu / window : 0);
  std::printf("server_cpu_us_per_evaluation: %.2f\n", acked ? server_cpu * 1e6 / static_cast<double>(acked) : 0);
  if (!counters.first_error.empty()) std::printf("first_error: %s\n", counters.first_error.c_str());
  if (o.keep_db) std::printf("database: %s\n", db.c_str());
  else std::filesystem::remove_all(dir);
  return 0;
}
