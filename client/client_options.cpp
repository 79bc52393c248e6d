#include "client/client_options.hpp"

#include <unistd.h>

#include <cctype>
#include <charconv>
#include <thread>
#include <vector>

#include "common/flags/flag_parser.hpp"
#include "common/protocol/token_file.hpp"

namespace strider::client {
namespace {

Diagnostic option_error(std::string_view option, std::string message) {
  Diagnostic d;
  d.file = "strider-client";
  d.element = "option '" + std::string(option) + "'";
  d.message = std::move(message);
  return d;
}

bool parse_u64(std::string_view text, std::uint64_t& out) {
  if (text.empty()) return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

// A whole number in [lo, hi], else a diagnostic naming the option.
bool whole_number(std::string_view option, std::string_view text, std::uint64_t lo,
                  std::uint64_t hi, std::uint64_t& out, Diagnostics& errors) {
  if (parse_u64(text, out) && out >= lo && out <= hi) return true;
  errors.push_back(option_error(option, "expects a whole number from " + std::to_string(lo) +
                                            " to " + std::to_string(hi) + ", got '" +
                                            std::string(text) + "'"));
  return false;
}

}  // namespace

std::string Endpoint::str() const {
  if (host.find(':') != std::string::npos) return "[" + host + "]:" + port;
  return host + ":" + port;
}

Result<Endpoint> parse_endpoint(std::string_view text) {
  const auto fail = [&](std::string why) {
    return Result<Endpoint>::failure(option_error("--connect", std::move(why)));
  };
  Endpoint e;
  std::string_view port;
  if (!text.empty() && text.front() == '[') {
    const std::size_t close = text.find(']');
    if (close == std::string_view::npos || close + 1 >= text.size() || text[close + 1] != ':')
      return fail("expects ADDR:PORT with an IPv6 address as [ADDR]:PORT, got '" + std::string(text) + "'");
    e.host = std::string(text.substr(1, close - 1));
    port = text.substr(close + 2);
  } else {
    const std::size_t colon = text.rfind(':');
    if (colon == std::string_view::npos)
      return fail("expects ADDR:PORT, got '" + std::string(text) + "' (no port)");
    e.host = std::string(text.substr(0, colon));
    port = text.substr(colon + 1);
  }
  if (e.host.empty()) return fail("expects ADDR:PORT, got '" + std::string(text) + "' (no address)");
  for (char c : e.host) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u >= 0x7F)
      return fail("the address '" + e.host + "' holds a space or a non-ASCII byte");
  }
  std::uint64_t p = 0;
  if (!parse_u64(port, p) || p < 1 || p > 65535)
    return fail("expects a port from 1 to 65535 after the last ':', got '" + std::string(port) + "'");
  e.port = std::to_string(p);
  return e;
}

bool valid_client_id(std::string_view id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' ||
                    c == ':' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string default_client_id() {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  std::string id;
  for (const char* p = host; *p; ++p) {
    const char c = *p;
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    id += ok ? c : '_';
  }
  if (id.empty()) id = "client";
  const std::string pid = "-" + std::to_string(static_cast<long>(getpid()));
  if (id.size() + pid.size() > 64) id.resize(64 - pid.size());
  return id + pid;
}

// The fault-injection flags exist only in the test build of the client
// (strider-client-faults, compiled with STRIDER_CLIENT_FAULT_INJECTION=1),
// so a production client cannot be told to lie, stall or crash.
#ifndef STRIDER_CLIENT_FAULT_INJECTION
#define STRIDER_CLIENT_FAULT_INJECTION 0
#endif
constexpr bool kFaultInjection = STRIDER_CLIENT_FAULT_INJECTION;

std::string client_usage() {
  return "usage: strider-client --connect ADDR:PORT [--token-file F] [--threads N]\n"
         "  --connect ADDR:PORT     server address: IPv4, [IPv6] or host name, and port\n"
         "  --token-file F          shared token (whole file, trailing newline stripped)\n"
         "  --threads N             simulation threads (default: all cores)\n"
         "  --client-id ID          identity sent to the server (default: host-pid)\n"
         "  --batch N               genomes per thread per work request (default 4)\n"
         "  --max-batch N           results per ResultBatch (default 4096)\n"
         "  --exit-when-idle S      exit after S seconds without work\n"
         "  --max-evaluations N     evaluate at most N genomes, then exit\n"
         "  --backoff-initial-ms N  first reconnect delay (default 500)\n"
         "  --backoff-max-ms N      longest reconnect delay (default 30000)\n"
         "  --connect-timeout-ms N, --handshake-timeout-ms N, --resend-after-ms N,\n"
         "  --response-timeout-ms N network timeouts (see docs/client.md)\n"
         "  --quiet                 log errors only\n"
         "  --version               print the build fingerprint and exit\n" +
         std::string(kFaultInjection ? "Test build: fault injection --eval-delay-ms N, --corrupt-fitness, --abort-evaluations\n"
                                     : "");
}

Result<ClientOptions> parse_client_options(std::span<const std::string_view> args) {
  ClientOptions o;
  o.threads = std::max(1u, std::thread::hardware_concurrency());
  o.threads = std::min<std::size_t>(o.threads, 4096);
  Diagnostics errors;
  bool have_connect = false;
  std::string client_id;
  // In the order values are checked, so diagnostics come in a fixed order.
  std::vector<std::string> valued = {
      "--connect",          "--token-file",       "--threads",            "--client-id",
      "--batch",            "--max-batch",        "--exit-when-idle",     "--max-evaluations",
      "--backoff-initial-ms", "--backoff-max-ms", "--connect-timeout-ms", "--handshake-timeout-ms",
      "--resend-after-ms",  "--response-timeout-ms"};
  flags::FlagSpec spec{{valued.begin(), valued.end()}, {"--help", "-h", "--version", "--quiet"}, {}};
  if (kFaultInjection) {
    valued.push_back("--eval-delay-ms");
    spec.with_value.insert("--eval-delay-ms");
    spec.switches.insert({"--corrupt-fitness", "--abort-evaluations"});
  }
  const flags::ParsedFlags parsed = flags::parse_flags(std::vector<std::string>(args.begin(), args.end()), spec);
  o.help = parsed.has("--help") || parsed.has("-h");
  o.version = parsed.has("--version");
  o.quiet = parsed.has("--quiet");
  o.corrupt_fitness = parsed.has("--corrupt-fitness");
  o.abort_evaluations = parsed.has("--abort-evaluations");
  constexpr std::uint64_t kDay_ms = 86'400'000;
  for (const std::string& arg : valued) {
    const auto value = parsed.value(arg);
    if (!value) continue;
    const std::string_view v = *value;
    std::uint64_t n = 0;
    if (arg == "--connect") {
      auto e = parse_endpoint(v);
      if (e.ok()) {
        o.server = e.value();
        have_connect = true;
      } else {
        errors.insert(errors.end(), e.errors().begin(), e.errors().end());
      }
    } else if (arg == "--token-file") {
      o.token_file = std::string(v);
      auto t = protocol::read_token_file(o.token_file);
      if (t.ok()) {
        o.token = std::move(t).value();
      } else {
        for (const Diagnostic& d : t.errors()) errors.push_back(option_error(arg, d.str()));
      }
    } else if (arg == "--threads") {
      if (whole_number(arg, v, 1, 4096, n, errors)) o.threads = n;
    } else if (arg == "--client-id") {
      client_id = std::string(v);
      if (!valid_client_id(client_id))
        errors.push_back(option_error(arg, "expects 1 to 64 characters of A-Z a-z 0-9 . _ : -, got '" +
                                               client_id + "'"));
    } else if (arg == "--batch") {
      if (whole_number(arg, v, 1, 4096, n, errors)) o.batch = n;
    } else if (arg == "--max-batch") {
      if (whole_number(arg, v, 1, 4096, n, errors)) o.max_batch = n;
    } else if (arg == "--exit-when-idle") {
      if (whole_number(arg, v, 1, 86'400, n, errors)) o.exit_when_idle = Millis(n * 1000);
    } else if (arg == "--max-evaluations") {
      if (whole_number(arg, v, 1, UINT64_MAX, n, errors)) o.max_evaluations = n;
    } else if (arg == "--backoff-initial-ms") {
      if (whole_number(arg, v, 1, kDay_ms, n, errors)) o.backoff_initial = Millis(n);
    } else if (arg == "--backoff-max-ms") {
      if (whole_number(arg, v, 1, kDay_ms, n, errors)) o.backoff_max = Millis(n);
    } else if (arg == "--connect-timeout-ms") {
      if (whole_number(arg, v, 1, kDay_ms, n, errors)) o.connect_timeout = Millis(n);
    } else if (arg == "--handshake-timeout-ms") {
      if (whole_number(arg, v, 1, kDay_ms, n, errors)) o.handshake_timeout = Millis(n);
    } else if (arg == "--resend-after-ms") {
      if (whole_number(arg, v, 1, kDay_ms, n, errors)) o.resend_after = Millis(n);
    } else if (arg == "--response-timeout-ms") {
      if (whole_number(arg, v, 1, kDay_ms, n, errors)) o.response_timeout = Millis(n);
    } else if (arg == "--eval-delay-ms") {
      if (whole_number(arg, v, 0, kDay_ms, n, errors)) o.eval_delay = Millis(n);
    }
  }
  if (parsed.problem)
    errors.push_back(option_error(parsed.problem->flag, parsed.problem->kind == flags::FlagProblem::Kind::needs_value
                                                            ? "needs a value"
                                                            : "given twice"));
  for (const std::string& extra : parsed.extras) errors.push_back(option_error(extra, "unknown option (see --help)"));
  if (o.help || o.version) return o;
  if (!have_connect && errors.empty())
    errors.push_back(option_error("--connect", "is required: strider-client --connect ADDR:PORT"));
  if (errors.empty() && o.threads * o.batch > 4096)
    errors.push_back(option_error("--batch", "threads x batch = " + std::to_string(o.threads * o.batch) +
                                                 " exceeds the 4096 genomes of one work request"));
  if (errors.empty() && o.backoff_max < o.backoff_initial)
    errors.push_back(option_error("--backoff-max-ms", "is below --backoff-initial-ms"));
  if (!errors.empty()) return errors;
  o.client_id = client_id.empty() ? default_client_id() : client_id;
  return o;
}

}  // namespace strider::client
