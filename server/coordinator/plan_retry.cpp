#include "server/coordinator/plan_retry.hpp"

namespace strider::server {

bool PlanRetry::retry(std::int64_t campaign, bool read_failed) {
  if (!read_failed) {
    reset(campaign);
    return false;
  }
  if (++failures_[campaign] < attempts_) return true;
  reset(campaign);
  return false;
}

int PlanRetry::failures(std::int64_t campaign) const {
  const auto it = failures_.find(campaign);
  return it == failures_.end() ? 0 : it->second;
}

}  // namespace strider::server
