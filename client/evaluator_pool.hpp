#pragma once
// The simulation threads: N workers take jobs from one FIFO work queue and
// hand each result to a callback (which posts it to the network thread).
// Each worker prepares ODE for itself and flushes denormals before its
// first job. Jobs still queued when the pool is destroyed are dropped;
// running ones finish first (an evaluation cannot be interrupted).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "client/model_cache.hpp"
#include "common/protocol/messages.hpp"

namespace strider::client {

struct EvaluationJob {
  std::shared_ptr<const CachedModel> model;
  std::uint64_t lease_id = 0;
  protocol::LeaseItem item;
};

struct EvaluationDone {
  std::uint64_t lease_id = 0;
  std::string model_hash;
  protocol::ResultItem result;
};

struct EvaluatorPoolOptions {
  std::size_t threads = 1;  // >= 1
  // Simulations run in each thread's persistent child process
  // (client/isolated_evaluation.hpp);
  // synthetic objectives, which cannot crash, always run in-process.
  bool isolate = true;
  // Test-only fault injection (docs/client.md).
  std::chrono::milliseconds eval_delay{0};  // sleep before each evaluation
  bool corrupt_fitness = false;             // report nextafter(fitness, +inf)
  bool abort_evaluations = false;           // the isolated child aborts
};

class EvaluatorPool {
 public:
  // `on_done` is called on a worker thread, once per job, never after the
  // destructor has returned.
  EvaluatorPool(EvaluatorPoolOptions options, std::function<void(EvaluationDone)> on_done);
  ~EvaluatorPool();
  EvaluatorPool(const EvaluatorPool&) = delete;
  EvaluatorPool& operator=(const EvaluatorPool&) = delete;

  void submit(std::vector<EvaluationJob> jobs);
  // Jobs waiting for a thread (not counting running ones).
  std::size_t queued() const;
  std::size_t threads() const { return workers_.size(); }
  // Time the threads have spent evaluating, summed over threads: with the
  // client's wall time it gives how much of the machine the server kept busy.
  std::chrono::nanoseconds busy() const { return std::chrono::nanoseconds(busy_ns_.load()); }

 private:
  void work();

  EvaluatorPoolOptions options_;
  std::function<void(EvaluationDone)> on_done_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<EvaluationJob> queue_;
  bool stopping_ = false;
  std::atomic<std::int64_t> busy_ns_{0};
  std::vector<std::thread> workers_;
};

}  // namespace strider::client
