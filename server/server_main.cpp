// strider-server --db FILE --listen ADDR:PORT [--token-file F] [--lease-seconds N] [--verification-seconds N]
//               [--http ADDR:PORT [--http-no-token-on-loopback]]
// Serves every active run in the database to simulator clients
// (docs/server.md), and with --http the dashboard (docs/dashboard.md).
// Prints "listening on ADDR:PORT" (and "dashboard on http://ADDR:PORT/")
// once bound; exits 0 on SIGINT/SIGTERM after draining.
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <charconv>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/flags/flag_parser.hpp"
#include "server/http/dashboard.hpp"
#include "server/net/server.hpp"
#include "common/protocol/token_file.hpp"
#include "server/store/store.hpp"

namespace {

constexpr const char* kUsage =
    "usage: strider-server --db FILE --listen ADDR:PORT [--token-file F] [--lease-seconds N]\n"
    "                      [--verification-seconds N] [--http ADDR:PORT [--http-no-token-on-loopback]]\n"
    "  --db FILE          the run database (created if missing)\n"
    "  --listen ADDR:PORT address to listen on, e.g. 127.0.0.1:7000 (port 0: any free port);\n"
    "                     any address other than loopback requires --token-file\n"
    "  --token-file F     shared cluster token (at least 16 bytes); clients must present it\n"
    "  --lease-seconds N  lease deadline (default 60)\n"
    "  --verification-seconds N  how long a candidate best waits for another client to\n"
    "                     take its verification before it is left unverified (default 10)\n"
    "  --http ADDR:PORT   also serve the dashboard there (off by default; docs/dashboard.md);\n"
    "                     browsers log in with the --token-file token\n"
    "  --http-no-token-on-loopback  browsers on this machine need no token (loopback peers\n"
    "                     naming a loopback host only)\n";

int usage_error(const std::string& message) {
  std::cerr << "strider-server: " << message << "\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace strider;
  const std::vector<std::string> args(argv + 1, argv + argc);
  const flags::ParsedFlags a = flags::parse_flags(
      args, {{"--db", "--listen", "--token-file", "--http", "--lease-seconds", "--verification-seconds"},
             {"--help", "-h", "--http-no-token-on-loopback"},
             {}});
  if (a.has("--help") || a.has("-h")) {
    std::cout << kUsage;
    return 0;
  }
  if (const auto problem = a.first_problem()) {
    switch (problem->kind) {
      case flags::FlagProblem::Kind::needs_value: return usage_error("missing value after " + problem->flag);
      case flags::FlagProblem::Kind::given_twice: return usage_error(problem->flag + " given twice");
      case flags::FlagProblem::Kind::unknown_flag:
      case flags::FlagProblem::Kind::unexpected_argument: return usage_error("unknown option " + problem->flag);
    }
  }
  const std::string db = a.value("--db").value_or(""), listen = a.value("--listen").value_or("");
  const std::string token_file = a.value("--token-file").value_or(""), http_listen = a.value("--http").value_or("");
  const bool http_no_token_on_loopback = a.has("--http-no-token-on-loopback");
  int lease_seconds = 60, verification_seconds = 10;
  // A given value must be a whole number of seconds from 1 to 86400.
  auto seconds = [&](const std::string& flag, int& out) -> std::optional<std::string> {
    const auto value = a.value(flag);
    if (!value) return std::nullopt;
    const auto [end, ec] = std::from_chars(value->data(), value->data() + value->size(), out);
    if (ec == std::errc() && end == value->data() + value->size() && out >= 1 && out <= 86400) return std::nullopt;
    return flag + " must be a whole number from 1 to 86400, got '" + *value + "'";
  };
  if (const auto bad = seconds("--lease-seconds", lease_seconds)) return usage_error(*bad);
  if (const auto bad = seconds("--verification-seconds", verification_seconds)) return usage_error(*bad);
  if (db.empty()) return usage_error("--db FILE is required");
  if (listen.empty()) return usage_error("--listen ADDR:PORT is required");
  if (http_no_token_on_loopback && http_listen.empty())
    return usage_error("--http-no-token-on-loopback needs --http ADDR:PORT");

  server::ServerOptions options;
  options.listen = listen;
  options.coordinator.run.lease_duration = std::chrono::seconds(lease_seconds);
  options.coordinator.run.verification_wait = std::chrono::seconds(verification_seconds);
  if (!token_file.empty()) {
    auto token = protocol::read_token_file(token_file);
    if (!token.ok()) {
      std::cerr << "strider-server: " << to_string(token.errors()) << "\n";
      return 1;
    }
    options.token = std::move(token).value();
  }
  auto log = [](std::string_view line) { std::cerr << "strider-server: " << line << "\n"; };

  boost::asio::io_context io;  // declared first: outlives the store's completions
  auto store = store::Store::open(db);
  if (!store.ok()) {
    std::cerr << "strider-server: " << to_string(store.errors()) << "\n";
    return 1;
  }
  const auto& recovery = store.value()->recovery();
  if (recovery.leases_expired > 0)
    log("recovered " + std::to_string(recovery.leases_expired) + " lease(s) outstanding at the last stop");
  server::http::DashboardOptions dashboard_options;
  dashboard_options.listen = http_listen;
  dashboard_options.auth = {options.token, http_no_token_on_loopback};
  if (!http_listen.empty()) {
    if (auto checked = server::http::check_dashboard_options(dashboard_options); !checked.ok())
      return usage_error(to_string(checked.errors()));
    options.coordinator.live_board = std::make_shared<server::LiveBoard>();
  }
  auto server = server::Server::create(io, *store.value(), options, log);
  if (!server.ok()) {
    std::cerr << "strider-server: " << to_string(server.errors()) << "\n";
    return 1;
  }
  std::cout << "listening on " << server.value()->listening() << std::endl;
  // On its own thread and read connection: a browser never waits on, or
  // holds up, the coordinator.
  std::unique_ptr<server::http::Dashboard> dashboard;
  if (!http_listen.empty()) {
    auto started = server::http::Dashboard::start(db, dashboard_options, options.coordinator.live_board, log);
    if (!started.ok()) {
      std::cerr << "strider-server: " << to_string(started.errors()) << "\n";
      return 1;
    }
    dashboard = std::move(started).value();
    std::cout << "dashboard on http://" << dashboard->listening() << "/" << std::endl;
  }
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (ec) return;
    log(std::string("received ") + (signal == SIGINT ? "SIGINT" : "SIGTERM"));
    server.value()->stop();
  });
  io.run();
  if (dashboard) dashboard->stop();
  dashboard.reset();
  server.value().reset();
  store.value().reset();  // drains the writer
  log("stopped");
  return 0;
}
