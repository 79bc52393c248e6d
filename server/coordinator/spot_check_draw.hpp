#pragma once
// Which results are spot-checked (re-evaluated by another client): a draw
// from the run's seed and the individual's (generation, index) only, never
// from arrival order, time or client, so a run with honest clients still
// depends only on its seed (docs/server.md "Verification").
#include <cstdint>

namespace strider::server {

// True if individual (generation, index) of the run seeded `seed` is checked
// when its evaluator's check rate is `rate` (0: never, 1: always).
bool spot_check_drawn(std::uint64_t seed, int generation, int index, double rate);

}  // namespace strider::server
