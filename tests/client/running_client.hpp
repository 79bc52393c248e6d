#pragma once
// A Client running in a background thread for session tests, with its log
// captured; the destructor stops it, so a failing test still ends.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "client/client.hpp"

namespace strider::client::testing {

class RunningClient {
 public:
  explicit RunningClient(ClientOptions options)
      : client_(std::move(options), [this](bool, std::string_view line) {
          std::lock_guard lock(mutex_);
          lines_.emplace_back(line);
        }) {
    thread_ = std::thread([this] {
      const int code = client_.run();
      std::lock_guard lock(mutex_);
      exit_code_ = code;
      done_ = true;
      cv_.notify_all();
    });
  }
  ~RunningClient() {
    client_.request_stop();
    thread_.join();
  }

  // Waits for run() to return; false on timeout.
  bool wait(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return done_; });
  }
  int exit_code() {
    std::lock_guard lock(mutex_);
    return exit_code_;
  }
  std::vector<std::string> log() {
    std::lock_guard lock(mutex_);
    return lines_;
  }
  bool logged(const std::string& line) {
    for (const auto& l : log())
      if (l == line) return true;
    return false;
  }
  Client& client() { return client_; }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::string> lines_;
  bool done_ = false;
  int exit_code_ = -1;
  Client client_;
  std::thread thread_;
};

}  // namespace strider::client::testing
