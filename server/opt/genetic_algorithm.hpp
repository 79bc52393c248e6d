#pragma once
// Generational GA (docs/method.md): tournament selection, uniform or BLX-alpha
// crossover, Gaussian mutation within per-gene bounds, elitism. Generation 0
// is uniform random inside the bounds (optionally seeded with given genomes,
// e.g. the parent run's best for gait morphing).
//
// Breeding generation g+1 from g (all draws from the one Rng, in this order):
//   1. elites: the elite_count best of g (fitness desc, index asc) are copied
//      to indices 0..k-1 with their fitness, so they cost no evaluation;
//   2. until full: two tournament winners, one draw for "crossover?", the
//      crossover's draws, then mutation of child 1 and child 2; children are
//      appended in order (a second child that does not fit is dropped).
// Since this only runs once every fitness of g is known and reads fitness by
// index, the order of tell() calls cannot change the next generation.
#include <cstdint>
#include <span>
#include <vector>

#include "common/core/rng.hpp"
#include "server/opt/ga_params.hpp"
#include "common/objective/gene_bound.hpp"
#include "server/opt/generational_optimizer.hpp"

namespace strider::opt {

class GeneticAlgorithm final : public GenerationalOptimizer {
 public:
  // Validates params, bounds (finite, lo < hi) and initial genomes (right
  // length, inside bounds); at most population_size initial genomes are used.
  static Result<GeneticAlgorithm> create(const GaParams& params, std::vector<GeneBound> bounds, std::uint64_t seed,
                                         const std::vector<std::vector<double>>& initial = {});
  static Result<GeneticAlgorithm> restore(std::span<const std::uint8_t> bytes);

  std::string_view kind() const override { return "ga"; }
  Result<TellOutcome> tell(int index, double fitness) override;
  Result<int> advance() override;
  bool done() const override;
  std::vector<std::uint8_t> save_state() const override;

  const GaParams& params() const { return params_; }
  // Best fitness so far after each completed generation (stall test input).
  const std::vector<double>& best_history() const { return best_history_; }

 private:
  GeneticAlgorithm(GaParams params, std::vector<GeneBound> bounds, std::uint64_t seed);
  bool stalled() const;

  GaParams params_;
  std::vector<double> best_history_;
};

}  // namespace strider::opt
