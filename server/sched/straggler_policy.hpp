#pragma once
// When a leased genome counts as a straggler, so that an idle client may get
// a duplicate of it (docs/server.md "Leases"): its holder is gone, or its
// lease is older than max(4 x the mean lease turnaround, a minimum age).
// The mean is an exponential moving average (weight 0.05) of the age at
// which leases' results came back, seeded by the first one. Pure, with
// explicit time.
#include <chrono>

#include "server/sched/lease_table.hpp"

namespace strider::sched {

class StragglerPolicy {
 public:
  static constexpr double kTurnaroundFactor = 4;
  static constexpr double kAverageWeight = 0.05;

  explicit StragglerPolicy(Clock::duration min_age) : min_age_(min_age) {}

  // A result came back `age` after its lease was issued.
  void observe_turnaround(Clock::duration age);
  double mean_turnaround_s() const { return mean_s_; }
  // How old a lease must be before its genomes are stragglers.
  Clock::duration age_limit() const;
  bool is_straggler(Clock::time_point issued, Clock::time_point now, bool holder_gone) const {
    return holder_gone || now - issued >= age_limit();
  }

 private:
  Clock::duration min_age_;
  double mean_s_ = 0;  // 0: nothing observed yet
};

}  // namespace strider::sched
