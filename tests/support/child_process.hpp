#pragma once
// Child processes for the tests and benchmarks: strider-server,
// strider-client and strider commands, started by the one fork/exec
// (common/core/spawn.hpp), each in its own process group, optionally inside
// a network namespace, with stdout and stderr in log files.
//
// Never a process left behind: the ChildProcess destructor kills the whole
// group with SIGKILL and reaps it (so a failed ASSERT that returns early
// still cleans up), and PR_SET_PDEATHSIG makes the kernel send SIGKILL to a
// child if the test binary itself dies (a ctest TIMEOUT, a crash).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/core/spawn.hpp"

namespace strider::testing {

using strider::SpawnOptions;

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ChildProcess {
 public:
  // Starts argv[0] (a path). Returns nullptr (and sets *error) when fork,
  // the log file or exec fails; an exec failure is reported here, not as a
  // silent exit status.
  static std::unique_ptr<ChildProcess> spawn(const std::vector<std::string>& argv, SpawnOptions options,
                                             std::string* error = nullptr) {
    options.death_signal = SIGKILL;  // a dead test binary leaves nothing running
    auto pid = spawn_process(argv, options);
    if (!pid.ok()) {
      if (error) *error = to_string(pid.errors());
      return nullptr;
    }
    return std::unique_ptr<ChildProcess>(new ChildProcess(pid.value(), argv, std::move(options)));
  }

  ~ChildProcess() { kill_now(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  const std::vector<std::string>& argv() const { return argv_; }
  const std::string& stdout_path() const { return options_.stdout_path; }
  std::string output() const { return read_file(options_.stdout_path); }
  std::string errors() const {
    return options_.stderr_path.empty() ? output() : read_file(options_.stderr_path);
  }

  // Reaps the child if it has exited; true while it runs.
  bool running() {
    if (exited_) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      exited_ = true;
      status_ = st;
    }
    return !exited_;
  }
  // Waits up to `limit` for the child to exit; true if it did.
  bool wait_for(std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (running()) {
      if (std::chrono::steady_clock::now() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }
  // Exit status once exited normally, else nothing.
  std::optional<int> exit_code() {
    if (running() || !WIFEXITED(status_)) return std::nullopt;
    return WEXITSTATUS(status_);
  }
  std::optional<int> term_signal() {
    if (running() || !WIFSIGNALED(status_)) return std::nullopt;
    return WTERMSIG(status_);
  }
  std::string describe_exit() {
    if (running()) return "still running";
    if (WIFEXITED(status_)) return "exited with status " + std::to_string(WEXITSTATUS(status_));
    if (WIFSIGNALED(status_)) return std::string("killed by signal ") + ::strsignal(WTERMSIG(status_));
    return "ended";
  }

  // Sends `sig` to the child's process group.
  void signal(int sig) {
    if (running()) ::kill(-pid_, sig);
  }
  // SIGKILL to the group, then reaps.
  void kill_now() {
    if (!running()) return;
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    wait_for(std::chrono::seconds(10));
  }
  // SIGTERM, then SIGKILL after `grace`. True if it stopped by itself.
  bool stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000)) {
    if (!running()) return true;
    signal(SIGTERM);
    if (wait_for(grace)) return true;
    kill_now();
    return false;
  }

 private:
  ChildProcess(pid_t pid, std::vector<std::string> argv, SpawnOptions options)
      : pid_(pid), argv_(std::move(argv)), options_(std::move(options)) {}
  pid_t pid_ = -1;
  std::vector<std::string> argv_;
  SpawnOptions options_;
  bool exited_ = false;
  int status_ = 0;
};

struct ProcessResult {
  int status = -1;  // exit status; -1 when killed or not started
  bool timed_out = false;
  std::string out, err;
};

// Runs a command to completion (killed after `limit`), capturing its output
// through files in `dir`.
inline ProcessResult run_command(const std::vector<std::string>& argv, const std::string& dir,
                                 std::chrono::milliseconds limit = std::chrono::seconds(60),
                                 const std::string& netns = "") {
  static int counter = 0;
  const std::string base = dir + "/cmd-" + std::to_string(++counter);
  ProcessResult r;
  std::string error;
  auto child = ChildProcess::spawn(argv, {base + ".out", base + ".err", netns}, &error);
  if (!child) {
    r.err = error;
    return r;
  }
  if (!child->wait_for(limit)) {
    r.timed_out = true;
    child->kill_now();
  }
  if (auto code = child->exit_code()) r.status = *code;
  r.out = read_file(base + ".out");
  r.err = read_file(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

}  // namespace strider::testing
