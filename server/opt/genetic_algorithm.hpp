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
#include "server/opt/optimizer.hpp"
#include "server/opt/optimizer_state.hpp"

namespace strider::opt {

class GeneticAlgorithm final : public Optimizer {
 public:
  // Validates params, bounds (finite, lo < hi) and initial genomes (right
  // length, inside bounds); at most population_size initial genomes are used.
  static Result<GeneticAlgorithm> create(const GaParams& params, std::vector<GeneBound> bounds, std::uint64_t seed,
                                         const std::vector<std::vector<double>>& initial = {});
  static Result<GeneticAlgorithm> restore(std::span<const std::uint8_t> bytes);

  std::string_view kind() const override { return "ga"; }
  int generation() const override { return generation_; }
  const std::vector<Candidate>& ask() const override { return population_; }
  std::vector<int> pending() const override;
  Result<TellOutcome> tell(int index, double fitness) override;
  bool generation_complete() const override { return tally_.told == static_cast<int>(population_.size()); }
  std::optional<GenerationSummary> summary() const override;
  Result<int> advance() override;
  std::optional<BestIndividual> best() const override { return tally_.best; }
  bool done() const override;
  std::int64_t evaluations() const override { return tally_.evaluations; }
  std::vector<std::uint8_t> save_state() const override;

  const GaParams& params() const { return params_; }
  const std::vector<GeneBound>& bounds() const { return bounds_; }
  std::uint64_t seed() const { return seed_; }
  // Best fitness so far after each completed generation (stall test input).
  const std::vector<double>& best_history() const { return best_history_; }

 private:
  GeneticAlgorithm(GaParams params, std::vector<GeneBound> bounds, std::uint64_t seed);
  bool stalled() const;

  GaParams params_;
  std::vector<GeneBound> bounds_;
  std::uint64_t seed_ = 0;
  Rng rng_;
  int generation_ = 0;
  std::vector<Candidate> population_;
  GenerationTally tally_;
  std::vector<double> best_history_;
};

}  // namespace strider::opt
