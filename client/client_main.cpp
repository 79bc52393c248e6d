// strider-client: a stateless simulator client of strider-server
// (docs/client.md). Exit status: 0 done or stopped by a signal, 2 bad
// command line, 3 the server refused the token.
#include <cstdio>
#include <string_view>
#include <vector>

#include "client/build_fingerprint.hpp"
#include "client/client.hpp"
#include "client/client_options.hpp"

int main(int argc, char** argv) {
  using namespace strider::client;
  std::vector<std::string_view> args(argv + 1, argv + argc);
  auto options = parse_client_options(args);
  if (!options.ok()) {
    for (const auto& d : options.errors()) std::fprintf(stderr, "%s\n", d.str().c_str());
    std::fprintf(stderr, "%s", client_usage().c_str());
    return kExitUsage;
  }
  if (options->help) {
    std::fputs(client_usage().c_str(), stdout);
    return kExitOk;
  }
  if (options->version) {
    std::printf("strider-client %s\n", build_fingerprint().c_str());
    return kExitOk;
  }
  Client client(options.value(), stderr_log(options->quiet), /*handle_signals=*/true);
  return client.run();
}
