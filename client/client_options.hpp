#pragma once
// Command line of strider-client (docs/client.md): where the server is, the
// shared token, how many simulation threads, and the knobs tests need.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "common/core/result.hpp"

namespace strider::client {

// A server address: host is an IPv4/IPv6 literal (without brackets) or a
// host name; port is decimal text, as the resolver wants it.
struct Endpoint {
  std::string host;
  std::string port;
  // "127.0.0.1:7878", "[::1]:7878", "head.example.org:7878".
  std::string str() const;
};

// "ADDR:PORT": "127.0.0.1:7878", "[::1]:7878", "::1:7878" (a bare IPv6
// literal: the last colon separates the port), "head.example.org:7878".
// Port 1..65535. Diagnostics name the option: "option '--connect': ...".
Result<Endpoint> parse_endpoint(std::string_view text);

using Millis = std::chrono::milliseconds;

struct ClientOptions {
  Endpoint server;
  std::string token;       // empty: no token (a loopback server without one)
  std::string token_file;  // where `token` came from, for messages
  std::size_t threads = 1; // simulation threads, 1..4096
  std::string client_id;   // 1..64 bytes of [A-Za-z0-9._:-]; default host-pid
  // Genomes per thread per WorkRequest; the client holds at most
  // 2 x threads x batch genomes (threads x batch <= 4096).
  std::size_t batch = 4;
  std::size_t max_batch = 4096;  // results per ResultBatch, 1..4096
  // > 0: exit 0 after this long with no lease and nothing unacknowledged.
  Millis exit_when_idle{0};
  // > 0: take at most this many genomes, exit 0 once all are acknowledged.
  std::uint64_t max_evaluations = 0;
  Millis backoff_initial{500};
  Millis backoff_max{30000};
  Millis connect_timeout{10000};    // resolve + TCP connect
  Millis handshake_timeout{10000};  // Hello to AuthResult
  Millis resend_after{10000};       // unacknowledged results resent on the same connection
  Millis response_timeout{60000};   // silence with something outstanding: reconnect
  bool quiet = false;               // log only errors
  bool help = false;                // --help was given
  bool version = false;             // --version: print the build fingerprint
  // Fault injection for the server's fault tests (docs/client.md): set only
  // by the test build's command line (strider-client-faults).
  Millis eval_delay{0};        // sleep this long before each evaluation
  bool corrupt_fitness = false;  // report nextafter(fitness, +inf) instead
  bool abort_evaluations = false;  // every simulation's child process aborts (crash isolation tests)
};

// Parses the arguments after argv[0]. Every problem is a diagnostic
// "strider-client: option '--threads': ...". --connect is required (unless
// --help). The default thread count is std::thread::hardware_concurrency().
Result<ClientOptions> parse_client_options(std::span<const std::string_view> args);

// The usage text printed by --help.
std::string client_usage();

// The default client id: "<hostname>-<pid>" reduced to the allowed
// characters and 64 bytes.
std::string default_client_id();

// True for 1..64 bytes of [A-Za-z0-9._:-] (the Hello rule).
bool valid_client_id(std::string_view id);

}  // namespace strider::client
