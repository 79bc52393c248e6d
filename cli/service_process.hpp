#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// Child processes for `strider local`: started with output to a log file,
// in their own process group (a terminal's Ctrl-C reaches only us, and we
// stop them in order), with PR_SET_PDEATHSIG so that they get SIGTERM even
// if we are killed with SIGKILL: never a process left behind.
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

// Starts argv[0] (a path) with stdin from /dev/null and stdout+stderr to
// log_path. An exec failure is reported here, not as a silent exit 127.
inline Result<ChildProcess> spawn(const std::vector<std::string>& argv, std::string name, std::string log_path) {
  ChildProcess c;
  c.name = std::move(name);
  c.log_path = std::move(log_path);
  const int log = ::open(c.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0)
    return Result<ChildProcess>::failure(
        Diagnostic{c.log_path, 0, "", "", std::string("cannot create log file: ") + std::strerror(errno)});
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    ::close(log);
    return Result<ChildProcess>::failure(Diagnostic{c.name, 0, "", "", "pipe failed"});
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(125);  // the parent died before prctl
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) ::dup2(in, 0);
    ::dup2(log, 1);
    ::dup2(log, 2);
    ::execv(args[0], args.data());
    const int e = errno;
    (void)!::write(report[1], &e, sizeof e);
    ::_exit(127);
  }
  ::close(log);
  ::close(report[1]);
  if (pid < 0) {
    ::close(report[0]);
    return Result<ChildProcess>::failure(Diagnostic{c.name, 0, "", "", std::string("fork failed: ") + std::strerror(errno)});
  }
  c.pid = pid;
  int e = 0;
  ssize_t n;
  do n = ::read(report[0], &e, sizeof e); while (n < 0 && errno == EINTR);
  ::close(report[0]);
  if (n == static_cast<ssize_t>(sizeof e)) {
    int st = 0;
    ::waitpid(pid, &st, 0);
    return Result<ChildProcess>::failure(
        Diagnostic{argv[0], 0, "", "", std::string("cannot execute: ") + std::strerror(e)});
  }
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
