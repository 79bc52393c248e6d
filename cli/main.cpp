// strider: the command-line front end. Each subcommand lives in its own
// cli/cmd_*.cpp file and registers itself (cli/command_registry.hpp).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli/command_registry.hpp"

namespace {
void print_usage() {
  auto cmds = strider::cli::commands();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::fprintf(stderr, "usage: strider COMMAND [options]\n\ncommands:\n");
  for (const auto& c : cmds) std::fprintf(stderr, "  %-14s %s\n", c.name.c_str(), c.summary.c_str());
  std::fprintf(stderr, "\n`strider COMMAND --help` describes a command's options.\n");
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    print_usage();
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  for (const auto& c : strider::cli::commands()) {
    if (c.name != name) continue;
    std::vector<std::string> args(argv + 1, argv + argc);
    try {
      return c.run(args);
    } catch (const std::exception& e) {
      // Commands report bad input themselves; this is the last line of
      // defence so that no input ever ends in an uncaught exception.
      std::fprintf(stderr, "strider %s: internal error: %s\n", name.c_str(), e.what());
      return 70;
    }
  }
  std::fprintf(stderr, "strider: unknown command '%s'\n\n", name.c_str());
  print_usage();
  return 2;
}
