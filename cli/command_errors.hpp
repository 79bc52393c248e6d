#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// How a subcommand reports a problem: one line "strider NAME: ..." on
// standard error per problem; a usage problem exits 2, a failure 1
// (docs/usage.md "Command lines and exit codes").
#include <cstdio>
#include <string>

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

}  // namespace strider::cli
