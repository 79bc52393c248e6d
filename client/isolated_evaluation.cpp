#include "client/isolated_evaluation.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>

#include "client/item_evaluator.hpp"
#include "common/sim/ode_runtime.hpp"

namespace strider::client {
namespace {

// The child's reply: one kind byte, then a WireResult and its text
// ('R'), or the solver's fatal message ('F'). Parent and child are the
// same binary, so the struct travels as its bytes.
struct WireResult {
  std::uint64_t individual_id;
  std::int32_t status;
  std::int32_t fell;
  double numbers[7];
  std::uint32_t text_bytes;
};
static_assert(std::is_trivially_copyable_v<WireResult>);

constexpr int kChildDone = 0;
constexpr int kChildSolverFatal = 3;

int g_reply_fd = -1;  // in the child only

void write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
}

// ODE's fatal handler in the child: only write and _exit.
void report_fatal_and_exit(const char* text) {
  const char kind = 'F';
  write_all(g_reply_fd, &kind, 1);
  write_all(g_reply_fd, text, std::strlen(text));
  ::_exit(kChildSolverFatal);
}

[[noreturn]] void run_child(int fd, const CachedModel& model, const protocol::LeaseItem& item,
                            const IsolationOptions& options) {
  g_reply_fd = fd;
  // Other workers' reply pipes and the server socket stay the parent's: a
  // sibling holding a pipe's write end would delay its end-of-file.
  if (fd > 3) ::close_range(3, static_cast<unsigned>(fd) - 1, 0);
  ::close_range(static_cast<unsigned>(fd) + 1, ~0U, 0);
  // The parent's signal handlers (asio's SIGINT/SIGTERM) are not ours.
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  sim::set_fatal_solver_handler(&report_fatal_and_exit);
  if (options.abort_in_child) std::abort();
  const protocol::ResultItem r = evaluate_lease_item(model, item);
  WireResult w{};
  w.individual_id = r.individual_id;
  w.status = static_cast<std::int32_t>(r.status);
  w.fell = r.fell ? 1 : 0;
  const double numbers[7] = {r.fitness,         r.fall_time_s,        r.speed_m_per_s,      r.cycle_time_s,
                             r.stride_length_m, r.metabolic_energy_j, r.mechanical_energy_j};
  std::memcpy(w.numbers, numbers, sizeof numbers);
  w.text_bytes = static_cast<std::uint32_t>(r.error_text.size());
  const char kind = 'R';
  write_all(fd, &kind, 1);
  write_all(fd, &w, sizeof w);
  write_all(fd, r.error_text.data(), r.error_text.size());
  // No destructors or atexit handlers: they belong to the parent's threads.
  ::_exit(kChildDone);
}

// Reads until the child closes its end, or the deadline passes (false).
bool read_reply(int fd, std::chrono::steady_clock::time_point deadline, std::string& out) {
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 60'000)));
    if (ready < 0 && errno != EINTR) return true;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    out.append(buffer, static_cast<std::size_t>(n));
  }
}

std::optional<protocol::ResultItem> decode_result(const std::string& reply) {
  if (reply.size() < 1 + sizeof(WireResult) || reply[0] != 'R') return std::nullopt;
  WireResult w;
  std::memcpy(&w, reply.data() + 1, sizeof w);
  if (reply.size() != 1 + sizeof w + w.text_bytes) return std::nullopt;
  protocol::ResultItem r;
  r.individual_id = w.individual_id;
  r.status = static_cast<protocol::EvaluationStatus>(w.status);
  r.fell = w.fell != 0;
  r.fitness = w.numbers[0];
  r.fall_time_s = w.numbers[1];
  r.speed_m_per_s = w.numbers[2];
  r.cycle_time_s = w.numbers[3];
  r.stride_length_m = w.numbers[4];
  r.metabolic_energy_j = w.numbers[5];
  r.mechanical_energy_j = w.numbers[6];
  r.error_text = reply.substr(1 + sizeof w);
  return r;
}

// A fatal solver state is a property of the model and genome, as a
// blow-up is: the item is diverged (recorded, never re-sent), scored as a
// diverged run that went nowhere (0, minus the model's fall penalty).
protocol::ResultItem solver_fatal_item(const CachedModel& model, const protocol::LeaseItem& item,
                                       const std::string& text) {
  protocol::ResultItem r = error_item(item.individual_id, "the simulation diverged: the solver stopped: " + text);
  r.status = protocol::EvaluationStatus::kDiverged;
  r.fell = true;
  if (model.model) {
    const CompiledModel& m = *model.model;
    r.fitness = -m.evaluation.fall_penalty_fraction * m.trunk_speed_m_s * m.world.time_limit_s;
  }
  return r;
}

}  // namespace

protocol::ResultItem evaluate_isolated(const CachedModel& model, const protocol::LeaseItem& item,
                                       const IsolationOptions& options) {
  const std::string who = "evaluation of individual " + std::to_string(item.individual_id);
  int fds[2];
  if (::pipe(fds) != 0)
    return error_item(item.individual_id, who + ": cannot create a pipe: " + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return error_item(item.individual_id, who + ": cannot start an evaluation process: " + std::strerror(e));
  }
  if (pid == 0) {
    ::close(fds[0]);
    run_child(fds[1], model, item, options);
  }
  ::close(fds[1]);
  std::string reply;
  const bool in_time = read_reply(fds[0], std::chrono::steady_clock::now() + options.deadline, reply);
  ::close(fds[0]);
  if (!in_time) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!in_time)
    return error_item(item.individual_id, who + " did not finish within " + std::to_string(options.deadline.count()) +
                                              " s and was stopped");
  if (WIFEXITED(status) && WEXITSTATUS(status) == kChildSolverFatal && !reply.empty() && reply[0] == 'F')
    return solver_fatal_item(model, item, reply.substr(1));
  if (WIFSIGNALED(status))
    return error_item(item.individual_id, who + " crashed (signal " + std::to_string(WTERMSIG(status)) + ", " +
                                              strsignal(WTERMSIG(status)) + "); the client carries on");
  if (WIFEXITED(status) && WEXITSTATUS(status) == kChildDone)
    if (auto r = decode_result(reply)) return *r;
  return error_item(item.individual_id, who + ": the evaluation process ended without a result (exit status " +
                                            std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

}  // namespace strider::client
