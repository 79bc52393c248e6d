#pragma once
// Seeded random generator (xoshiro256**, seeded by splitmix64). Every
// stochastic component owns one; there is no global generator. The full state
// is four 64-bit words so it can be stored with a run and restored exactly.
// Distributions are implemented here (not std::*_distribution) so that the
// same seed gives the same numbers with every standard library.
#include <array>
#include <cstdint>

namespace strider {

class Rng {
 public:
  using State = std::array<std::uint64_t, 4>;

  explicit Rng(std::uint64_t seed);
  static Rng from_state(const State& state);

  std::uint64_t next_u64();
  // Uniform in [0, 1) with 53 random bits.
  double uniform01();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi);
  // Uniform integer in [0, n), n > 0, without modulo bias.
  std::uint64_t below(std::uint64_t n);
  // Standard normal (Marsaglia polar method; caches the second value).
  double normal();

  State state() const { return s_; }
  // The cached normal deviate is part of the state a saved run must keep.
  bool has_spare_normal() const { return has_spare_; }
  double spare_normal() const { return spare_; }
  void set_spare_normal(bool has, double value) { has_spare_ = has; spare_ = value; }

 private:
  Rng() = default;
  State s_{};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace strider
