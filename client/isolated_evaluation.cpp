#include "client/isolated_evaluation.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "client/item_evaluator.hpp"
#include "common/core/reported_metrics.hpp"
#include "common/sim/ode_runtime.hpp"

namespace strider::client {
namespace {

// Parent and child are the same binary (a fork), so the frames' fixed
// parts travel as their bytes.
//
// Request: WireRequest, then hash_bytes of hash, text_bytes of model text
// (0 when the child has the model), genome_count doubles.
struct WireRequest {
  std::uint64_t individual_id;
  std::uint32_t hash_bytes;
  std::uint32_t text_bytes;
  std::uint32_t genome_count;
};
// Reply: one kind byte, then a WireResult and its text ('R'), or a
// uint32 length and the solver's fatal message ('F', after which the
// child exits).
struct WireResult {
  std::uint64_t individual_id;
  std::int32_t status;
  std::int32_t fell;
  double numbers[1 + kReportedMetricCount];  // fitness, then the reported metrics
  std::uint32_t text_bytes;
};
static_assert(std::is_trivially_copyable_v<WireRequest>);
static_assert(std::is_trivially_copyable_v<WireResult>);

// Far above any real frame (a model text is a few 100 kB); a larger length
// is a broken frame.
constexpr std::uint32_t kMaxFrameBytes = 64u << 20;

constexpr int kChildDone = 0;
constexpr int kChildSolverFatal = 3;
constexpr int kChildBadRequest = 4;

int g_child_fd = -1;  // in the child only

bool write_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

// Blocking read of exactly n bytes; false at end-of-file or an error.
bool read_all(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t k = ::read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

enum class Read { kOk, kEnd, kLate };

// Exactly n bytes by the deadline.
Read read_until(int fd, void* data, std::size_t n, std::chrono::steady_clock::time_point deadline) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return Read::kLate;
    pollfd pf{fd, POLLIN, 0};
    const int ready = ::poll(&pf, 1, static_cast<int>(std::min<long long>(left.count(), 60'000)));
    if (ready < 0 && errno != EINTR) return Read::kEnd;
    if (ready <= 0) continue;
    const ssize_t k = ::read(fd, p, n);
    if (k < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (k <= 0) return Read::kEnd;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return Read::kOk;
}

// ODE's fatal handler in the child: only write and _exit.
void report_fatal_and_exit(const char* text) {
  const char kind = 'F';
  const auto n = static_cast<std::uint32_t>(std::strlen(text));
  write_all(g_child_fd, &kind, 1);
  write_all(g_child_fd, &n, sizeof n);
  write_all(g_child_fd, text, n);
  ::_exit(kChildSolverFatal);
}

void close_all_but(int keep) {
  // Other workers' sockets and the server's stay the parent's: a sibling
  // holding a socket's end would delay its end-of-file.
  if (keep > 3) ::close_range(3, static_cast<unsigned>(keep) - 1, 0);
  ::close_range(static_cast<unsigned>(keep) + 1, ~0U, 0);
}

bool send_result(int fd, const protocol::ResultItem& r) {
  WireResult w{};
  w.individual_id = r.individual_id;
  w.status = static_cast<std::int32_t>(r.status);
  w.fell = r.fell ? 1 : 0;
#define STRIDER_METRIC_VALUE(name) r.name,
  const double numbers[] = {r.fitness, STRIDER_REPORTED_METRICS(STRIDER_METRIC_VALUE)};
#undef STRIDER_METRIC_VALUE
  static_assert(sizeof numbers == sizeof w.numbers);
  std::memcpy(w.numbers, numbers, sizeof numbers);
  w.text_bytes = static_cast<std::uint32_t>(r.error_text.size());
  std::string frame(1, 'R');
  frame.append(reinterpret_cast<const char*>(&w), sizeof w);
  frame += r.error_text;
  return write_all(fd, frame.data(), frame.size());
}

// The child's loop: a request, an evaluation, a reply, until end-of-file.
// `first` is the model the child was forked for (its memory is the
// parent's at the fork, and nothing in the child frees it).
[[noreturn]] void run_child(int fd, pid_t parent, const CachedModel& first, const IsolationOptions& options) {
  g_child_fd = fd;
  // Dies with the thread that forked it (the evaluator's), and does not
  // start if that is already gone.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(kChildDone);
  close_all_but(fd);
  // The parent's signal handlers (asio's SIGINT/SIGTERM) are not ours; a
  // terminal's ^C is the parent's to handle (it closes our socket).
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_DFL);
  ::signal(SIGPIPE, SIG_IGN);
  sim::set_fatal_solver_handler(&report_fatal_and_exit);
  ModelCache compiled;  // models met after the fork, by hash
  std::string hash, text;
  protocol::LeaseItem item;
  for (;;) {
    WireRequest rq;
    if (!read_all(fd, &rq, sizeof rq)) ::_exit(kChildDone);  // the evaluator closed, or the client died
    if (rq.hash_bytes > 256 || rq.text_bytes > kMaxFrameBytes || rq.genome_count > kMaxFrameBytes / sizeof(double))
      ::_exit(kChildBadRequest);
    hash.resize(rq.hash_bytes);
    text.resize(rq.text_bytes);
    item.individual_id = rq.individual_id;
    item.genome.resize(rq.genome_count);
    if (!read_all(fd, hash.data(), hash.size()) || !read_all(fd, text.data(), text.size()) ||
        !read_all(fd, item.genome.data(), item.genome.size() * sizeof(double)))
      ::_exit(kChildBadRequest);
    if (options.abort_in_child) std::abort();
    const CachedModel* model = nullptr;
    std::shared_ptr<const CachedModel> held;
    if (hash == first.hash) {
      model = &first;
    } else if ((held = compiled.find(hash))) {
      model = held.get();
    } else if (!text.empty()) {
      auto added = compiled.add(hash, text);
      if (added.ok()) {
        held = added.value();
        model = held.get();
      }
    }
    const protocol::ResultItem r =
        model ? evaluate_lease_item(*model, item)
              : error_item(item.individual_id, "evaluation of individual " + std::to_string(item.individual_id) +
                                                   ": the evaluation process could not compile the model");
    if (!send_result(fd, r)) ::_exit(kChildDone);
  }
}

std::optional<protocol::ResultItem> decode_result(const WireResult& w, std::string text) {
  protocol::ResultItem r;
  r.individual_id = w.individual_id;
  r.status = static_cast<protocol::EvaluationStatus>(w.status);
  r.fell = w.fell != 0;
  r.fitness = w.numbers[0];
  std::size_t k = 1;
#define STRIDER_READ_METRIC(name) r.name = w.numbers[k++];
  STRIDER_REPORTED_METRICS(STRIDER_READ_METRIC)
#undef STRIDER_READ_METRIC
  r.error_text = std::move(text);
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

IsolatedEvaluator::IsolatedEvaluator(IsolationOptions options) : options_(options) {}

IsolatedEvaluator::~IsolatedEvaluator() {
  if (pid_ > 0) stop_child(/*kill=*/true);
}

bool IsolatedEvaluator::start(const CachedModel& model, std::string& error) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    error = std::string("cannot create a socket pair: ") + std::strerror(errno);
    return false;
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    error = std::string("cannot start an evaluation process: ") + std::strerror(e);
    return false;
  }
  if (pid == 0) run_child(fds[1], parent, model, options_);  // closes fds[0] with the rest
  ::close(fds[1]);
  fd_ = fds[0];
  pid_ = pid;
  ++started_;
  child_models_.clear();
  child_models_.insert(model.hash);
  return true;
}

int IsolatedEvaluator::stop_child(bool kill) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (kill) ::kill(pid_, SIGKILL);
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  child_models_.clear();
  return status;
}

protocol::ResultItem IsolatedEvaluator::evaluate(const CachedModel& model, const protocol::LeaseItem& item) {
  const std::string who = "evaluation of individual " + std::to_string(item.individual_id);
  // A child that died while idle (killed from outside) is replaced.
  if (pid_ > 0) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      ::close(fd_);
      fd_ = -1;
      pid_ = -1;
      child_models_.clear();
    }
  }
  // A model without a text (built in memory) can only reach a child by a fork.
  if (pid_ > 0 && child_models_.count(model.hash) == 0 && model.text.empty()) stop_child(/*kill=*/true);
  std::string frame;
  for (int attempt = 0;; ++attempt) {
    if (pid_ <= 0) {
      std::string error;
      if (!start(model, error)) return error_item(item.individual_id, who + ": " + error);
    }
    const bool send_text = child_models_.count(model.hash) == 0;
    WireRequest rq{};
    rq.individual_id = item.individual_id;
    rq.hash_bytes = static_cast<std::uint32_t>(model.hash.size());
    rq.text_bytes = send_text ? static_cast<std::uint32_t>(model.text.size()) : 0;
    rq.genome_count = static_cast<std::uint32_t>(item.genome.size());
    frame.assign(reinterpret_cast<const char*>(&rq), sizeof rq);
    frame += model.hash;
    if (send_text) frame += model.text;
    frame.append(reinterpret_cast<const char*>(item.genome.data()), item.genome.size() * sizeof(double));
    if (write_all(fd_, frame.data(), frame.size())) {
      if (send_text) child_models_.insert(model.hash);
      break;
    }
    // The idle child died between items (killed from outside): once more
    // with a fresh one.
    stop_child(/*kill=*/true);
    if (attempt == 1) return error_item(item.individual_id, who + ": the evaluation process does not take requests");
  }

  const auto deadline = std::chrono::steady_clock::now() + options_.deadline;
  char kind = 0;
  Read got = read_until(fd_, &kind, 1, deadline);
  int status = 0;
  bool reaped = false;
  if (got == Read::kOk && kind == 'R') {
    WireResult w;
    got = read_until(fd_, &w, sizeof w, deadline);
    if (got == Read::kOk && w.text_bytes <= kMaxFrameBytes) {
      std::string text(w.text_bytes, '\0');
      got = read_until(fd_, text.data(), text.size(), deadline);
      if (got == Read::kOk) return *decode_result(w, std::move(text));
    }
  } else if (got == Read::kOk && kind == 'F') {
    std::uint32_t n = 0;
    got = read_until(fd_, &n, sizeof n, deadline);
    std::string text(std::min(n, kMaxFrameBytes), '\0');
    if (got == Read::kOk) got = read_until(fd_, text.data(), text.size(), deadline);
    if (got != Read::kLate) {
      // The child exits right after its message; replaced at the next item.
      status = stop_child(/*kill=*/got != Read::kOk);
      reaped = true;
      if (got == Read::kOk && WIFEXITED(status) && WEXITSTATUS(status) == kChildSolverFatal)
        return solver_fatal_item(model, item, text);
    }
  }
  if (got == Read::kLate) {
    stop_child(/*kill=*/true);
    return error_item(item.individual_id, who + " did not finish within " + std::to_string(options_.deadline.count()) +
                                              " s and was stopped");
  }
  // End of file, a broken frame or a fatal frame without the fatal exit:
  // the child is gone or no longer to be trusted.
  if (!reaped) status = stop_child(/*kill=*/got == Read::kOk);
  if (WIFSIGNALED(status))
    return error_item(item.individual_id, who + " crashed (signal " + std::to_string(WTERMSIG(status)) + ", " +
                                              strsignal(WTERMSIG(status)) + "); the client carries on");
  return error_item(item.individual_id, who + ": the evaluation process ended without a result (exit status " +
                                            std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

}  // namespace strider::client
