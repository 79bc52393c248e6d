#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// A command with actions (`strider run create ...`, `strider campaign
// export ...`): no action or --help prints the usage (exit 2 or 0); an
// action runs with its own flags from args[1] on; any other word is a usage
// error that lists the actions.
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "cli/command_errors.hpp"

namespace strider::cli {

using Action = std::function<int(const std::vector<std::string>& args)>;

inline int run_action(const std::vector<std::string>& args, const char* usage,
                      const std::vector<std::pair<std::string, Action>>& actions, const CommandErrors& errors) {
  if (args.size() < 2 || args[1] == "--help" || args[1] == "-h") {
    std::fputs(usage, args.size() < 2 ? stderr : stdout);
    return args.size() < 2 ? 2 : 0;
  }
  // args[0] is the command: drop it so that the action's flags start at [1].
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  std::string names;
  for (const auto& [name, action] : actions) {
    if (name == args[1]) return action(rest);
    names += (names.empty() ? "" : ", ") + name;
  }
  return errors.fail("unknown action '" + args[1] + "' (" + names + ")\n" + usage);
}

}  // namespace strider::cli
