#include "client/backoff.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace strider::client {

Backoff::Backoff(BackoffParams params, std::uint64_t seed)
    : params_(params), rng_(seed), nominal_(params.initial) {
  assert(params.initial.count() > 0 && params.initial <= params.max);
  assert(params.multiplier >= 1.0 && params.jitter >= 0.0 && params.jitter < 1.0);
}

std::chrono::milliseconds Backoff::next_delay() {
  const double nominal_ms = static_cast<double>(nominal_.count());
  const double factor = 1.0 - params_.jitter * rng_.uniform01();  // in (1 - jitter, 1]
  const auto delay = std::chrono::milliseconds(
      std::max<std::int64_t>(1, std::llround(nominal_ms * factor)));
  ++failures_;
  const double grown = std::min(nominal_ms * params_.multiplier, static_cast<double>(params_.max.count()));
  nominal_ = std::chrono::milliseconds(std::llround(grown));
  return std::min(delay, params_.max);
}

void Backoff::reset() {
  nominal_ = params_.initial;
  failures_ = 0;
}

}  // namespace strider::client
