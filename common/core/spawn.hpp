#pragma once
// The one fork/exec of Strider: `strider local` starts its server and
// clients with it (cli/service_process.hpp), the tests and benchmarks their
// processes (tests/support/child_process.hpp). The child gets its own
// process group (a terminal's Ctrl-C reaches only the parent, which stops
// its children in order), stdin from /dev/null, stdout and stderr in files,
// optionally a network namespace, and a signal from the kernel if the
// parent dies (PR_SET_PDEATHSIG): never a process left behind.
#include <sys/types.h>

#include <csignal>
#include <string>
#include <vector>

#include "common/core/result.hpp"

namespace strider {

struct SpawnOptions {
  std::string stdout_path;  // required: created (truncated)
  std::string stderr_path;  // empty: the same file as stdout
  std::string netns;        // empty: this network namespace; else a name under /var/run/netns
  int death_signal = SIGTERM;  // what the child gets when the parent dies
};

// Starts argv[0] (a path) and returns its pid. A log file that cannot be
// created, a namespace that cannot be entered and an exec that fails are
// reported here, naming the file or program, not as a silent exit status.
Result<pid_t> spawn_process(const std::vector<std::string>& argv, const SpawnOptions& options);

}  // namespace strider
