#pragma once
// Reconnect back-off: exponential growth from `initial` by `multiplier` per
// failed attempt, capped at `max`, with jitter drawn from a seeded Rng so
// that a cluster's clients, restarted together, do not reconnect in step.
// The type holds no clock: callers add the delay to their own time.
#include <chrono>
#include <cstdint>

#include "common/core/rng.hpp"

namespace strider::client {

struct BackoffParams {
  std::chrono::milliseconds initial{500};
  std::chrono::milliseconds max{30000};
  double multiplier = 2.0;  // >= 1
  // Each delay is the nominal delay times a factor uniform in
  // [1 - jitter, 1]: never above the cap, never below (1 - jitter) of it.
  double jitter = 0.25;  // in [0, 1)
};

class Backoff {
 public:
  // Preconditions: 0 < initial <= max, multiplier >= 1, 0 <= jitter < 1.
  Backoff(BackoffParams params, std::uint64_t seed);

  // The delay before the next attempt; each call counts one failed attempt.
  std::chrono::milliseconds next_delay();
  // The nominal (unjittered) delay the next call will scale.
  std::chrono::milliseconds nominal_delay() const { return nominal_; }
  // After a successful session: the next delay starts from `initial` again.
  void reset();
  // Failed attempts since the last reset.
  std::uint64_t failures() const { return failures_; }
  const BackoffParams& params() const { return params_; }

 private:
  BackoffParams params_;
  Rng rng_;
  std::chrono::milliseconds nominal_;
  std::uint64_t failures_ = 0;
};

}  // namespace strider::client
