#pragma once
// What the coordinator does when a campaign's next round cannot be planned
// (docs/campaigns.md "Crash safety"). A failed database read among the
// planner's lookups may be transient (a busy or briefly unreadable file),
// and pausing a campaign that runs for days for it would leave the clients
// idle until someone resumes it: the plan is tried again at the next polls,
// up to `attempts` failed reads in a row, before the campaign is paused
// with the reason. Any other failure (a model that does not load, a morph
// that fails) is deterministic, so trying again cannot help: it pauses at
// once.
#include <cstdint>
#include <map>

namespace strider::server {

inline constexpr int kPlanReadAttempts = 30;  // about 30 s at the default 1-s poll

class PlanRetry {
 public:
  explicit PlanRetry(int attempts = kPlanReadAttempts) : attempts_(attempts) {}

  // After a failed plan of `campaign`: true to try again at the next poll,
  // false to pause it. read_failed: a database lookup of the plan failed.
  bool retry(std::int64_t campaign, bool read_failed);
  // The failed reads in a row so far (1 after the first).
  int failures(std::int64_t campaign) const;
  // After a plan that succeeded, or once the campaign is paused.
  void reset(std::int64_t campaign) { failures_.erase(campaign); }
  int attempts() const { return attempts_; }

 private:
  int attempts_;
  std::map<std::int64_t, int> failures_;
};

}  // namespace strider::server
