#pragma once
// The single writer thread with group commit. Any thread submits a request
// (a function that writes through the writer's connection); the writer takes
// everything pending, runs it in ONE transaction (each request inside its own
// SAVEPOINT, so a failing request is undone alone) and COMMITs. Only after
// COMMIT has returned does it fulfil each request's future and call its
// completion: that is the moment the server may acknowledge a result to a
// client, because the data is then durable (synchronous=FULL, see store.hpp).
// Batching is what makes FULL affordable: one fsync per batch, not per
// result; while one batch commits, the next one queues up.
//
// Completions run on the writer thread in submission order: keep them short
// (post to the network thread; never block, never submit-and-wait).
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>

#include "common/core/result.hpp"
#include "server/store/sqlite_db.hpp"

namespace strider::store {

// What a request returns: a row id, a count, 0/1 for "did it change" ...
using WriteResult = Result<std::int64_t>;

class Writer {
 public:
  using Request = std::function<WriteResult(SqliteDb&)>;
  using Completion = std::function<void(const WriteResult&)>;

  struct Stats {
    std::int64_t requests = 0;
    std::int64_t transactions = 0;
    std::int64_t largest_batch = 0;
  };

  // Takes ownership of the connection and starts the thread.
  explicit Writer(SqliteDb db, std::size_t max_batch = 10000);
  // Drains every pending request, then stops.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Queues a request; the future (and the completion, if any) is fulfilled
  // after the transaction holding the request has committed, or with the
  // error if the request or the COMMIT failed.
  std::future<WriteResult> submit(Request request, Completion on_commit = {});
  Stats stats() const;

 private:
  struct Item {
    Request request;
    Completion completion;
    std::promise<WriteResult> promise;
  };
  void loop();
  void run_batch(std::deque<Item>& batch);

  SqliteDb db_;
  std::size_t max_batch_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Item> queue_;
  bool stopping_ = false;
  Stats stats_;
  std::thread thread_;  // last: starts after everything above exists
};

}  // namespace strider::store
