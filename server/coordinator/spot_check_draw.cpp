#include "server/coordinator/spot_check_draw.hpp"

#include "common/core/rng.hpp"

namespace strider::server {
namespace {
// Keeps the draw's stream apart from the optimiser's, which starts from the
// same seed.
constexpr std::uint64_t kSpotCheckStream = 0x5350'4f54'4348'4b31ULL;  // "SPOTCHK1"
}  // namespace

bool spot_check_drawn(std::uint64_t seed, int generation, int index, double rate) {
  if (rate <= 0) return false;
  if (rate >= 1) return true;
  const std::uint64_t key = Rng(seed ^ kSpotCheckStream).next_u64() +
                            (static_cast<std::uint64_t>(generation) << 20 | static_cast<std::uint64_t>(index));
  return Rng(key).uniform01() < rate;
}

}  // namespace strider::server
