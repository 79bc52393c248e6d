#include "server/store/writer.hpp"

#include <vector>

namespace strider::store {

Writer::Writer(SqliteDb db, std::size_t max_batch)
    : db_(std::move(db)), max_batch_(max_batch), thread_([this] { loop(); }) {}

Writer::~Writer() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

std::future<WriteResult> Writer::submit(Request request, Completion on_commit) {
  Item item{std::move(request), std::move(on_commit), {}};
  auto future = item.promise.get_future();
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(item));
  }
  wake_.notify_one();
  return future;
}

Writer::Stats Writer::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

void Writer::loop() {
  for (;;) {
    std::deque<Item> batch;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      while (!queue_.empty() && batch.size() < max_batch_) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    run_batch(batch);
  }
}

void Writer::run_batch(std::deque<Item>& batch) {
  std::vector<WriteResult> results;
  results.reserve(batch.size());
  Status begin = db_.exec("BEGIN IMMEDIATE");
  if (begin.ok()) {
    for (Item& item : batch) {
      if (Status s = db_.exec("SAVEPOINT request"); !s.ok()) {
        results.emplace_back(s.errors());
        continue;
      }
      WriteResult r = item.request(db_);
      db_.reset_cached();
      if (!r.ok()) (void)db_.exec("ROLLBACK TO request");
      (void)db_.exec("RELEASE request");
      results.push_back(std::move(r));
    }
    if (Status commit = db_.exec("COMMIT"); !commit.ok()) {
      (void)db_.exec("ROLLBACK");
      Diagnostics d = commit.errors();
      d.front().message = "COMMIT failed, nothing of this batch was stored: " + d.front().message;
      for (auto& r : results) r = WriteResult(d);
    }
  } else {
    for (std::size_t i = 0; i < batch.size(); ++i) results.emplace_back(begin.errors());
  }
  {
    std::lock_guard lock(mutex_);
    stats_.requests += static_cast<std::int64_t>(batch.size());
    stats_.transactions += 1;
    stats_.largest_batch = std::max<std::int64_t>(stats_.largest_batch, static_cast<std::int64_t>(batch.size()));
  }
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (batch[i].completion) batch[i].completion(results[i]);
    batch[i].promise.set_value(std::move(results[i]));
  }
}

}  // namespace strider::store
