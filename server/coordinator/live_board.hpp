#pragma once
// The coordinator's live figures, published once per statistics tick for
// readers on other threads (the dashboard): the io thread replaces the
// snapshot under a mutex, a reader takes a shared pointer to the latest one.
// Neither side ever waits for the other longer than a pointer copy.
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/store/store_types.hpp"

namespace strider::server {

struct LiveClient {
  std::int64_t id = 0;          // clients.id
  std::string name;
  std::string peer;             // "127.0.0.1:40122" of its first connection
  std::int64_t connections = 0;
  std::int64_t results = 0;     // results accepted since the server started
  double evaluations_per_s = 0; // over the last statistics interval
};

struct LiveSnapshot {
  std::int64_t updated_ms = 0;  // wall clock
  std::int64_t started_ms = 0;
  std::string listen;
  std::vector<LiveClient> clients;            // in id order
  std::vector<store::RunLiveStats> runs;      // the active runs, in id order
};

class LiveBoard {
 public:
  void publish(LiveSnapshot snapshot) {
    auto next = std::make_shared<const LiveSnapshot>(std::move(snapshot));
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = std::move(next);
  }
  // Nothing before the first tick.
  std::shared_ptr<const LiveSnapshot> latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const LiveSnapshot> latest_;
};

}  // namespace strider::server
