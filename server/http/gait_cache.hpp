#pragma once
// Best gaits as the dashboard draws them: a genome re-simulated on its model
// with a kinematics trace, turned into JSON once and kept by (model hash,
// genome). A simulation costs about one evaluation, so it runs on a worker
// thread of its own at low priority: a request for a gait not yet computed
// answers "computing" at once and the page asks again.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <list>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace strider::server::http {

// The stick figure's frame rate: smooth enough to watch, small to send.
inline constexpr double kGaitFrameInterval_s = 0.02;

class GaitCache {
 public:
  static constexpr std::size_t kMaxQueued = 4;
  explicit GaitCache(std::size_t capacity = 16);
  ~GaitCache();  // finishes the simulation under way, drops the queue
  GaitCache(const GaitCache&) = delete;
  GaitCache& operator=(const GaitCache&) = delete;

  enum class State { computing, ready, failed };
  struct Entry {
    State state = State::computing;
    std::shared_ptr<const nlohmann::json> gait;  // ready: see gait_json()
    std::string error;                           // failed
  };

  // The gait of `genes` on the model `model_hash` (whose text is
  // `model_xml`); the first request of a key queues its simulation (unless
  // kMaxQueued are already waiting: then it is only "computing", and a
  // later request queues it).
  Entry request(const std::string& model_hash, const std::string& model_xml, const std::vector<double>& genes);

 private:
  struct Job {
    std::string key, model_hash, model_xml;
    std::vector<double> genes;
  };
  void work();
  void store(const std::string& key, Entry entry);

  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::deque<Job> queue_;
  std::list<std::pair<std::string, Entry>> entries_;  // most recently used first
  std::thread worker_;
};

// The simulation itself (the worker's job; also for tests): the trace's
// columns, the bones joining them (pairs of point names: segment by
// segment), frames as [time_s, x, y, ...], and the run's outcome.
nlohmann::json gait_json(const std::string& model_xml, const std::string& model_hash,
                         const std::vector<double>& genes, std::string* error);

}  // namespace strider::server::http
