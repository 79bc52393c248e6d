#include "server/http/gait_cache.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstring>

#include "common/core/sha256.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::server::http {
namespace {

std::string cache_key(const std::string& model_hash, const std::vector<double>& genes) {
  std::string bytes(genes.size() * sizeof(double), '\0');
  if (!genes.empty()) std::memcpy(bytes.data(), genes.data(), bytes.size());
  return model_hash + ":" + sha256_hex(bytes);
}

}  // namespace

nlohmann::json gait_json(const std::string& model_xml, const std::string& model_hash, const std::vector<double>& genes,
                         std::string* error) {
  auto model = load_model_text(model_xml, "model " + model_hash);
  if (!model.ok()) {
    *error = to_string(model.errors());
    return {};
  }
  const CompiledModel& m = model.value();
  sim::EvaluationOptions options;
  options.kinematics_interval_s = kGaitFrameInterval_s;
  // The nominal run (start speed x1, the search step) rather than the worst
  // of the robustness set: the gait the genome was bred for.
  options.start_speed_factors = {1.0};
  options.step_factors = {1.0};
  auto result = sim::evaluate(m, genes, options, "best genome");
  if (!result.ok()) {
    *error = to_string(result.errors());
    return {};
  }
  const sim::EvaluationResult& r = result.value();

  // Bones: the trunk from rear to front and to each joint it carries; every
  // other segment from its proximal joint to the joints and contacts it carries.
  nlohmann::json bones = nlohmann::json::array();
  for (std::size_t s = 0; s < m.segments.size(); ++s) {
    std::string proximal;
    if (s == m.trunk.value) {
      bones.push_back({"trunk_rear", "trunk_front"});
      proximal = "trunk_rear";
    } else {
      for (const Joint& j : m.joints)
        if (j.child.value == s) proximal = j.name;
    }
    if (proximal.empty()) continue;
    for (const Joint& j : m.joints)
      if (j.parent.value == s) bones.push_back({proximal, j.name});
    for (const Contact& c : m.contacts)
      if (c.segment.value == s) bones.push_back({proximal, c.name});
  }
  nlohmann::json columns = nlohmann::json::array();
  for (const auto& c : r.kinematics.columns) columns.push_back(c);
  nlohmann::json frames = nlohmann::json::array();
  for (const auto& f : r.kinematics.frames) {
    nlohmann::json row = nlohmann::json::array();
    row.push_back(f.time_s);
    for (double v : f.values) row.push_back(v);
    frames.push_back(std::move(row));
  }
  return nlohmann::json{{"model_hash", model_hash},
                        {"model_name", m.name},
                        {"frame_interval_s", kGaitFrameInterval_s},
                        {"dt_s", r.dt_s},
                        {"duration_s", r.duration_s},
                        {"distance_m", r.distance_m},
                        {"speed_m_s", r.speed_m_s},
                        {"cycle_time_s", r.cycle_time_s},
                        {"fell", r.fell},
                        {"fall_time_s", r.fell ? nlohmann::json(r.fall_time_s) : nlohmann::json()},
                        {"columns", std::move(columns)},
                        {"bones", std::move(bones)},
                        {"frames", std::move(frames)}};
}

GaitCache::GaitCache(std::size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {
  worker_ = std::thread([this] { work(); });
}

GaitCache::~GaitCache() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  worker_.join();
}

GaitCache::Entry GaitCache::request(const std::string& model_hash, const std::string& model_xml,
                                    const std::vector<double>& genes) {
  const std::string key = cache_key(model_hash, genes);
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (it->first == key) {
      entries_.splice(entries_.begin(), entries_, it);
      return it->second;
    }
  if (queue_.size() >= kMaxQueued) return Entry{};
  entries_.emplace_front(key, Entry{});
  if (entries_.size() > capacity_) {
    // Drop the least recently used entry that is not waiting for its result.
    for (auto it = std::prev(entries_.end()); it != entries_.begin(); --it)
      if (it->second.state != State::computing) {
        entries_.erase(it);
        break;
      }
  }
  queue_.push_back({key, model_hash, model_xml, genes});
  wake_.notify_one();
  return Entry{};
}

void GaitCache::store(const std::string& key, Entry entry) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [k, e] : entries_)
    if (k == key) {
      e = std::move(entry);
      return;
    }
  entries_.emplace_front(key, std::move(entry));
}

void GaitCache::work() {
  // Below the coordinator and the clients on a shared machine: a browser
  // looking at a gait must not take CPU from the search.
  (void)::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), 10);
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    Entry entry;
    std::string error;
    nlohmann::json gait = gait_json(job.model_xml, job.model_hash, job.genes, &error);
    if (error.empty()) {
      entry.state = State::ready;
      entry.gait = std::make_shared<const nlohmann::json>(std::move(gait));
    } else {
      entry.state = State::failed;
      entry.error = error;
    }
    store(job.key, std::move(entry));
  }
}

}  // namespace strider::server::http
