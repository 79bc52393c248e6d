#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// How a subcommand reports a problem: one line "strider NAME: ..." on
// standard error per problem; a usage problem exits 2, a failure 1
// (docs/usage.md "Command lines and exit codes").
#include <cstdio>
#include <initializer_list>
#include <optional>
#include <string>

#include "cli/args.hpp"
#include "common/core/diagnostic.hpp"

namespace strider::cli {

class CommandErrors {
 public:
  explicit constexpr CommandErrors(const char* command) : command_(command) {}
  int fail(const std::string& message, int status = 2) const {
    std::fprintf(stderr, "strider %s: %s\n", command_, message.c_str());
    return status;
  }
  int fail_diagnostics(const Diagnostics& errors) const {
    for (const auto& d : errors) std::fprintf(stderr, "strider %s: %s\n", command_, d.str().c_str());
    return 1;
  }

 private:
  const char* command_;
};

// How every subcommand starts: --help prints the usage (exit 0); a
// parse error or a missing required flag is a usage error reported through
// `fail`. Returns the exit status to stop with, or nothing to go on.
inline std::optional<int> check_usage(const ParsedArgs& a, const char* usage, std::initializer_list<const char*> required,
                                      const CommandErrors& errors) {
  if (a.has("--help")) {
    std::fputs(usage, stdout);
    return 0;
  }
  if (!a.error.empty()) return errors.fail(a.error + "\n" + usage);
  for (const char* flag : required)
    if (!a.has(flag)) return errors.fail(std::string(flag) + " is required\n" + usage);
  return std::nullopt;
}

}  // namespace strider::cli
