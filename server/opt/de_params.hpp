#pragma once
// Parameters of differential evolution (server/opt/differential_evolution.hpp).
// Stored with every run in runs.ga_params (the column holds the parameters of
// whichever optimiser runs.optimiser_kind names) in the same text form as
// GaParams: one `key = value` per line, '#' comments, missing keys take the
// defaults below, doubles in their shortest exact form.
#include <string>
#include <string_view>

#include "common/core/diagnostic.hpp"
#include "common/core/result.hpp"

namespace strider::opt {

// Largest population DE may ask for: individual indices must fit the
// server's 20-bit wire field.
inline constexpr int kDeMaxPopulation = 1 << 20;

// How a trial's mutant vector is built from the parents (x: parents, F: the
// individual's scale factor, r1 != r2 != r3 != i drawn uniformly):
// - rand1:  v = x_r1 + F (x_r2 - x_r3)                       (DE/rand/1)
// - pbest1: v = x_i + F (x_pbest - x_i) + F (x_r1 - x_r2),    (DE/current-to-pbest/1,
//           x_pbest one of the best ceil(pbest_fraction NP)     without an archive)
enum class DeStrategy { rand1, pbest1 };
std::string_view to_string(DeStrategy strategy);

struct DeParams {
  int population_size = 50;   // NP, parents and trials per generation, >= 4
  int max_generations = 1000; // generations evaluated at most (0 .. max-1)
  DeStrategy strategy = DeStrategy::rand1;
  double pbest_fraction = 0.1;  // pbest1 only: share of the parents x_pbest is drawn from, (0, 1]
  // Early stop, as the GA's: done when the best fitness improved by no more
  // than stall_fraction * |best| over the last stall_generations
  // generations. stall_generations = 0 disables it.
  int stall_generations = 0;
  double stall_fraction = 0.001;

  // Every violated constraint, each naming the key; empty when valid.
  Diagnostics validate(std::string_view source = "de params") const;
  std::string to_text() const;
  // Parses and validates; diagnostics carry the line number.
  static Result<DeParams> from_text(std::string_view text, std::string_view source = "de params");

  bool operator==(const DeParams&) const = default;
};

}  // namespace strider::opt
