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
#include <string>
#include <string_view>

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
  std::string db, listen, token_file, http_listen;
  bool http_no_token_on_loopback = false;
  int lease_seconds = 60;
  int verification_seconds = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (arg == "--http-no-token-on-loopback") {
      http_no_token_on_loopback = true;
      continue;
    }
    if (i + 1 >= argc) return usage_error("missing value after " + std::string(arg));
    const std::string value = argv[++i];
    if (arg == "--db") db = value;
    else if (arg == "--listen") listen = value;
    else if (arg == "--token-file") token_file = value;
    else if (arg == "--http") http_listen = value;
    else if (arg == "--lease-seconds") {
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), lease_seconds);
      if (ec != std::errc() || end != value.data() + value.size() || lease_seconds < 1 || lease_seconds > 86400)
        return usage_error("--lease-seconds must be a whole number from 1 to 86400, got '" + value + "'");
    } else if (arg == "--verification-seconds") {
      const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), verification_seconds);
      if (ec != std::errc() || end != value.data() + value.size() || verification_seconds < 1 ||
          verification_seconds > 86400)
        return usage_error("--verification-seconds must be a whole number from 1 to 86400, got '" + value + "'");
    } else {
      return usage_error("unknown option " + std::string(arg));
    }
  }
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
