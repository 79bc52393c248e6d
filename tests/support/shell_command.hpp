#pragma once
// Runs a shell command and captures what it writes to standard output, so
// tests that drive a built executable all run and read it one way. The
// caller's command says where standard error goes (e.g. "2>&1") and whether
// a `timeout` bounds it.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace strider::testing {

struct CommandResult {
  int status = -1;  // the exit status; -1 if it could not run or did not exit normally
  std::string out;
};

inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// Runs a built executable (strider, strider-server, ...) with `args` (shell
// words) for at most `limit_s` seconds (then status 124), its standard error
// into the output unless `stderr_to` names a file for it.
inline CommandResult run_executable(const std::string& exe, const std::string& args, int limit_s = 120,
                                    const std::string& stderr_to = "&1") {
  return run_shell("timeout -k 5 " + std::to_string(limit_s) + " " + exe + " " + args + " 2>" + stderr_to);
}

}  // namespace strider::testing
