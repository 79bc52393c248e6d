#pragma once
// Child processes for the tests and benchmarks (the one fork/exec helper):
// strider-server, strider-client and strider commands, each in its own
// process group, optionally inside a network namespace, with stdout and
// stderr in log files.
//
// Never a process left behind: the ChildProcess destructor kills the whole
// group with SIGKILL and reaps it (so a failed ASSERT that returns early
// still cleans up), and PR_SET_PDEATHSIG makes the kernel send SIGKILL to a
// child if the test binary itself dies (a ctest TIMEOUT, a crash).
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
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

namespace strider::testing {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct SpawnOptions {
  std::string stdout_path;  // required
  std::string stderr_path;  // empty: same file as stdout
  std::string netns;        // empty: this network namespace; else a name under /var/run/netns
};

class ChildProcess {
 public:
  // Starts argv[0] (a path). Returns nullptr (and sets *error) when fork,
  // the log file or exec fails; an exec failure is reported here, not as a
  // silent exit status.
  static std::unique_ptr<ChildProcess> spawn(const std::vector<std::string>& argv, const SpawnOptions& options,
                                             std::string* error = nullptr) {
    auto fail = [&](const std::string& what) -> std::unique_ptr<ChildProcess> {
      if (error) *error = what;
      return nullptr;
    };
    const int out = ::open(options.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out < 0) return fail("cannot create " + options.stdout_path + ": " + std::strerror(errno));
    int err = out;
    if (!options.stderr_path.empty()) {
      err = ::open(options.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (err < 0) {
        ::close(out);
        return fail("cannot create " + options.stderr_path + ": " + std::strerror(errno));
      }
    }
    int ns = -1;
    if (!options.netns.empty()) {
      const std::string path = "/var/run/netns/" + options.netns;
      ns = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (ns < 0) {
        ::close(out);
        if (err != out) ::close(err);
        return fail("cannot open " + path + ": " + std::strerror(errno));
      }
    }
    int report[2];
    if (::pipe2(report, O_CLOEXEC) != 0) return fail("pipe2 failed");
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid == 0) {
      // Only async-signal-safe calls until exec.
      ::setpgid(0, 0);
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(125);
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      int code = 0;
      if (ns >= 0 && ::setns(ns, CLONE_NEWNET) != 0) code = errno;
      if (code == 0) {
        const int in = ::open("/dev/null", O_RDONLY);
        if (in >= 0) ::dup2(in, 0);
        ::dup2(out, 1);
        ::dup2(err, 2);
        ::execv(args[0], args.data());
        code = errno;
      }
      const ssize_t ignored = ::write(report[1], &code, sizeof code);
      (void)ignored;
      ::_exit(127);
    }
    ::close(report[1]);
    ::close(out);
    if (err != out) ::close(err);
    if (ns >= 0) ::close(ns);
    if (pid < 0) {
      ::close(report[0]);
      return fail("fork failed");
    }
    ::setpgid(pid, pid);  // also here: no race with an early kill of the group
    int code = 0;
    const ssize_t got = ::read(report[0], &code, sizeof code);
    ::close(report[0]);
    std::unique_ptr<ChildProcess> child(new ChildProcess(pid, argv, options));
    if (got == static_cast<ssize_t>(sizeof code)) {
      child->wait_for(std::chrono::seconds(5));
      return fail("cannot start " + argv[0] + (options.netns.empty() ? "" : " in netns " + options.netns) + ": " +
                  std::strerror(code));
    }
    return child;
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
