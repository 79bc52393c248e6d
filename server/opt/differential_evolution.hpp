#pragma once
// Differential evolution with self-adapting control parameters (jDE: Brest,
// Greiner, Boskovic, Mernik and Zumer 2006, IEEE Trans. Evol. Comput.
// 10:646-657), behind the ask/tell interface.
//
// Why it is here beside the GA: DE's survivor selection is one to one (a
// trial replaces only its own parent, and only if it is at least as fit), so
// distinct gaits survive side by side in the population, where the GA's
// tournament selection lets one early upright gait take it over
// (docs/optimiser.md "Search").
//
// Generation 0 is uniform random inside the bounds (optionally seeded with
// given genomes); once told, it becomes the parents. Each later generation is
// NP trials, trial i built from parent i (all draws from the one Rng, in
// index order):
//   1. control parameters: with probability 0.1 a new F uniform in [0.1, 1),
//      else the parent's; with probability 0.1 a new CR uniform in [0, 1),
//      else the parent's (first generation: F 0.5, CR 0.9);
//   2. the mutant v (DeParams::strategy), from distinct parents other than i;
//   3. binomial crossover: gene j from v with probability CR (and always for
//      one gene drawn uniformly), else the parent's;
//   4. a gene of v outside its bounds is put half way between the parent's
//      gene and the bound it crossed, which keeps it inside while letting it
//      approach a bound geometrically (many gait activations sit at 0 or 1).
// Selection, once every trial is told: trial i replaces parent i, with its F
// and CR, if its fitness >= the parent's. Only whole generations are read,
// by index, so tell order cannot change the run.
#include <cstdint>
#include <span>
#include <vector>

#include "common/core/rng.hpp"
#include "common/objective/gene_bound.hpp"
#include "server/opt/de_params.hpp"
#include "server/opt/optimizer.hpp"

namespace strider::opt {

class DifferentialEvolution final : public Optimizer {
 public:
  // Validates params, bounds (finite, lo < hi) and initial genomes (right
  // length, inside bounds); at most population_size initial genomes are used.
  static Result<DifferentialEvolution> create(const DeParams& params, std::vector<GeneBound> bounds,
                                              std::uint64_t seed, const std::vector<std::vector<double>>& initial = {});
  static Result<DifferentialEvolution> restore(std::span<const std::uint8_t> bytes);

  std::string_view kind() const override { return "de"; }
  int generation() const override { return generation_; }
  const std::vector<Candidate>& ask() const override { return trials_; }
  std::vector<int> pending() const override;
  Result<TellOutcome> tell(int index, double fitness) override;
  bool generation_complete() const override { return told_ == static_cast<int>(trials_.size()); }
  std::optional<GenerationSummary> summary() const override;
  Result<int> advance() override;
  std::optional<BestIndividual> best() const override { return best_; }
  bool done() const override;
  std::int64_t evaluations() const override { return evaluations_; }
  std::vector<std::uint8_t> save_state() const override;

  const DeParams& params() const { return params_; }

  // One member of the population: genes, fitness (always known for a
  // parent) and its control parameters.
  struct Member {
    std::vector<double> genes;
    double fitness = 0.0;
    double f = 0.5;   // scale factor F
    double cr = 0.9;  // crossover rate CR
  };

 private:
  DifferentialEvolution(DeParams params, std::vector<GeneBound> bounds, std::uint64_t seed);
  void breed_trials();
  std::vector<double> mutant(std::size_t i, double f, const std::vector<std::size_t>& by_fitness);
  bool stalled() const;

  DeParams params_;
  std::vector<GeneBound> bounds_;
  std::uint64_t seed_ = 0;
  Rng rng_;
  int generation_ = 0;
  std::vector<Member> parents_;   // empty during generation 0
  std::vector<Candidate> trials_;  // the current generation
  std::vector<double> trial_f_, trial_cr_;
  int told_ = 0;
  std::optional<BestIndividual> best_;
  std::vector<double> best_history_;
  std::int64_t evaluations_ = 0;
};

}  // namespace strider::opt
