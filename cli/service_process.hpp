#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// Child processes for `strider local`: started (common/core/spawn.hpp) with
// output to a log file, in their own process group (a terminal's Ctrl-C
// reaches only us, and we stop them in order), and stopped in order.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "common/core/result.hpp"
#include "common/core/spawn.hpp"

namespace strider::cli::service {

struct ChildProcess {
  std::string name;      // "strider-server", "strider-client 1"
  std::string log_path;  // stdout and stderr
  pid_t pid = -1;
  bool exited = false;
  int wait_status = 0;

  bool running() const { return pid > 0 && !exited; }
  // Reaps the child if it has exited (non-blocking); true once it is gone
  // (or was never started).
  bool poll() {
    if (!running()) return true;
    int st = 0;
    const pid_t r = ::waitpid(pid, &st, WNOHANG);
    if (r == pid) {
      exited = true;
      wait_status = st;
    }
    return exited;
  }
  std::string describe_exit() const {
    if (WIFEXITED(wait_status)) return "exited with status " + std::to_string(WEXITSTATUS(wait_status));
    if (WIFSIGNALED(wait_status)) return std::string("killed by signal ") + strsignal(WTERMSIG(wait_status));
    return "ended";
  }
};

// Starts argv[0] (a path) with stdout+stderr to log_path
// (common/core/spawn.hpp: own process group, SIGTERM if we die).
inline Result<ChildProcess> spawn(const std::vector<std::string>& argv, std::string name, std::string log_path) {
  ChildProcess c;
  c.name = std::move(name);
  c.log_path = std::move(log_path);
  SpawnOptions options;
  options.stdout_path = c.log_path;
  auto pid = spawn_process(argv, options);
  if (!pid.ok()) return pid.errors();
  c.pid = pid.value();
  return c;
}

// SIGTERM to every running child, up to `grace` for them to exit, then
// SIGKILL to the rest; returns only when every child is reaped.
inline void stop_all(std::vector<ChildProcess*> children, std::chrono::milliseconds grace) {
  for (ChildProcess* c : children)
    if (c->running() && !c->poll()) ::kill(c->pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  for (;;) {
    bool any = false;
    for (ChildProcess* c : children) any = !c->poll() || any;  // poll every child
    if (!any || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (ChildProcess* c : children) {
    if (!c->running()) continue;
    ::kill(c->pid, SIGKILL);
    int st = 0;
    while (::waitpid(c->pid, &st, 0) < 0 && errno == EINTR) {
    }
    c->exited = true;
    c->wait_status = st;
  }
}

}  // namespace strider::cli::service
