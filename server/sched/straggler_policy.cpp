#include "server/sched/straggler_policy.hpp"

#include <algorithm>

namespace strider::sched {

void StragglerPolicy::observe_turnaround(Clock::duration age) {
  const double s = std::chrono::duration<double>(age).count();
  mean_s_ = mean_s_ == 0 ? s : (1 - kAverageWeight) * mean_s_ + kAverageWeight * s;
}

Clock::duration StragglerPolicy::age_limit() const {
  return std::max<Clock::duration>(
      min_age_, std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kTurnaroundFactor * mean_s_)));
}

}  // namespace strider::sched
