#include "common/core/spawn.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace strider {
namespace {

Result<pid_t> failure(const std::string& what, const std::string& why) {
  return Result<pid_t>::failure(Diagnostic{what, 0, "", "", why});
}

}  // namespace

Result<pid_t> spawn_process(const std::vector<std::string>& argv, const SpawnOptions& options) {
  if (argv.empty()) return failure("spawn", "no program given");
  const int out = ::open(options.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) return failure(options.stdout_path, std::string("cannot create log file: ") + std::strerror(errno));
  int err = out;
  int ns = -1;
  const auto close_files = [&] {
    ::close(out);
    if (err != out) ::close(err);
    if (ns >= 0) ::close(ns);
  };
  if (!options.stderr_path.empty()) {
    err = ::open(options.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (err < 0) {
      err = out;
      close_files();
      return failure(options.stderr_path, std::string("cannot create log file: ") + std::strerror(errno));
    }
  }
  if (!options.netns.empty()) {
    const std::string path = "/var/run/netns/" + options.netns;
    ns = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (ns < 0) {
      const int e = errno;
      close_files();
      return failure(path, std::string("cannot open network namespace: ") + std::strerror(e));
    }
  }
  // The child writes its errno here if it cannot exec; the pipe closes on a
  // successful exec (O_CLOEXEC), so the parent reads nothing.
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    close_files();
    return failure(argv[0], "pipe failed");
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls until exec.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, options.death_signal);
    if (::getppid() != parent) ::_exit(125);  // the parent died before prctl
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
    (void)!::write(report[1], &code, sizeof code);
    ::_exit(127);
  }
  ::close(report[1]);
  close_files();
  if (pid < 0) {
    const int e = errno;
    ::close(report[0]);
    return failure(argv[0], std::string("fork failed: ") + std::strerror(e));
  }
  ::setpgid(pid, pid);  // also here: no race with an early kill of the group
  int code = 0;
  ssize_t n;
  do n = ::read(report[0], &code, sizeof code); while (n < 0 && errno == EINTR);
  ::close(report[0]);
  if (n == static_cast<ssize_t>(sizeof code)) {
    int st = 0;
    ::waitpid(pid, &st, 0);
    return failure(argv[0], std::string(options.netns.empty() ? "cannot execute: " : "cannot start in netns " + options.netns + ": ") +
                                std::strerror(code));
  }
  return pid;
}

}  // namespace strider
