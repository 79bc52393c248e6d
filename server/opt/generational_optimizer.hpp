#pragma once
// What the GA and CMA-ES keep alike: the bounds, the seed and the one Rng,
// and the current generation (its candidates and the tally of what was
// told). The ask/tell half of the interface is answered here once; each
// optimiser adds how it breeds (advance), when it is done, and its state.
#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "common/core/rng.hpp"
#include "common/objective/gene_bound.hpp"
#include "server/opt/optimizer.hpp"
#include "server/opt/optimizer_state.hpp"

namespace strider::opt {

class GenerationalOptimizer : public Optimizer {
 public:
  int generation() const override { return generation_; }
  const std::vector<Candidate>& ask() const override { return population_; }
  std::vector<int> pending() const override { return pending_indices(population_); }
  Result<TellOutcome> tell(int index, double fitness) override {
    return tell_candidate(kind(), generation_, index, fitness, population_, tally_);
  }
  bool generation_complete() const override { return tally_.told == static_cast<int>(population_.size()); }
  std::optional<GenerationSummary> summary() const override {
    if (!generation_complete()) return std::nullopt;
    return summarise(generation_, population_);
  }
  std::optional<BestIndividual> best() const override { return tally_.best; }
  std::int64_t evaluations() const override { return tally_.evaluations; }

  const std::vector<GeneBound>& bounds() const { return bounds_; }
  std::uint64_t seed() const { return seed_; }

 protected:
  GenerationalOptimizer(std::vector<GeneBound> bounds, std::uint64_t seed)
      : bounds_(std::move(bounds)), seed_(seed), rng_(seed) {}

  std::vector<GeneBound> bounds_;
  std::uint64_t seed_ = 0;
  Rng rng_;
  int generation_ = 0;
  std::vector<Candidate> population_;
  GenerationTally tally_;
};

}  // namespace strider::opt
