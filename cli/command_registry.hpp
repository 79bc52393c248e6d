#pragma once
// The `strider` command's subcommands register themselves here, one file
// each (cli/cmd_*.cpp), so adding a subcommand touches no shared file.
#include <string>
#include <vector>

namespace strider::cli {

// argv[0] is the subcommand name; returns the process exit status.
using CommandFn = int (*)(const std::vector<std::string>& args);

struct Command {
  std::string name;
  std::string summary;  // one line for `strider --help`
  CommandFn run;
};

// Call from a namespace-scope initializer in the command's own file:
//   static const bool kRegistered = register_command({"simulate", "...", &run});
bool register_command(Command command);
const std::vector<Command>& commands();

}  // namespace strider::cli
