#include "cli/command_registry.hpp"

namespace strider::cli {
namespace {
std::vector<Command>& registry() {
  static std::vector<Command> all;  // function-local: safe during static init
  return all;
}
}  // namespace

bool register_command(Command command) {
  registry().push_back(std::move(command));
  return true;
}

const std::vector<Command>& commands() { return registry(); }

}  // namespace strider::cli
