#include "client/evaluator_pool.hpp"

#include <cmath>
#include <limits>

#include "client/isolated_evaluation.hpp"
#include "client/item_evaluator.hpp"
#include "common/core/denormals.hpp"
#include "common/sim/ode_runtime.hpp"

namespace strider::client {

EvaluatorPool::EvaluatorPool(EvaluatorPoolOptions options, std::function<void(EvaluationDone)> on_done)
    : options_(options), on_done_(std::move(on_done)) {
  const std::size_t n = options_.threads == 0 ? 1 : options_.threads;
  workers_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) workers_.emplace_back([this] { work(); });
}

EvaluatorPool::~EvaluatorPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void EvaluatorPool::submit(std::vector<EvaluationJob> jobs) {
  {
    std::lock_guard lock(mutex_);
    for (EvaluationJob& j : jobs) queue_.push_back(std::move(j));
  }
  wake_.notify_all();
}

std::size_t EvaluatorPool::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

void EvaluatorPool::work() {
  sim::prepare_ode_for_this_thread();
  flush_denormals_on_this_thread();
  // This thread's evaluation child, forked at its first simulation (after
  // the preparation above, which it inherits) and stopped when the thread
  // ends.
  IsolationOptions isolation;
  isolation.abort_in_child = options_.abort_evaluations;
  IsolatedEvaluator isolated(isolation);
  for (;;) {
    EvaluationJob job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      if (options_.eval_delay.count() > 0) {
        // Interruptible, so a test client with a long delay still exits at once.
        if (wake_.wait_for(lock, options_.eval_delay, [&] { return stopping_; })) return;
      }
    }
    EvaluationDone done;
    done.lease_id = job.lease_id;
    done.model_hash = job.model->hash;
    const auto started = std::chrono::steady_clock::now();
    if (options_.isolate && job.model->model) {
      done.result = isolated.evaluate(*job.model, job.item);
    } else {
      done.result = evaluate_lease_item(*job.model, job.item);
    }
    busy_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - started).count();
    if (options_.corrupt_fitness)
      done.result.fitness = std::nextafter(done.result.fitness, std::numeric_limits<double>::infinity());
    on_done_(std::move(done));
  }
}

}  // namespace strider::client
