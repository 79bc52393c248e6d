#pragma once
// The gene layout derived from a model (docs/method.md "Controller and genome"):
// gene 0 is the gait cycle time (s); gene 1 + 5 m + k is muscle m's
// activation level in period k (0-4) of the first half-cycle, muscles in
// model order. The gene count is therefore 1 + 5 x muscles (61 for 12).
#include <cstddef>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "common/model/model.hpp"
#include "common/objective/gene_bound.hpp"

namespace strider::genome {

inline constexpr std::size_t kLevelsPerHalfCycle = 5;
inline constexpr std::size_t kPeriodsPerCycle = 2 * kLevelsPerHalfCycle;

using Genome = std::vector<double>;

class GenomeLayout {
 public:
  explicit GenomeLayout(const CompiledModel& model);

  std::size_t gene_count() const { return bounds_.size(); }
  std::size_t muscle_count() const { return muscle_names_.size(); }
  static constexpr std::size_t cycle_time_gene() { return 0; }
  static constexpr std::size_t level_gene(std::size_t muscle, std::size_t level) {
    return 1 + kLevelsPerHalfCycle * muscle + level;
  }
  const opt::GeneBound& bounds(std::size_t gene) const { return bounds_[gene]; }
  // The optimiser's bounds as they are: an optimiser searches within these.
  const std::vector<opt::GeneBound>& all_bounds() const { return bounds_; }

  // What gene i controls: "cycle time" or "knee_extensor_left level 1".
  // Precondition: gene < gene_count().
  std::string describe(std::size_t gene) const;

  // Every problem of a genome (wrong length, NaN/inf, out of bounds), one
  // diagnostic per gene, naming the gene index and what it controls, e.g.
  // "gene 17 (knee_extensor_left level 1) = 1.3 is above the bound 1".
  // `source` names where the genome came from (file path, "<random>").
  Diagnostics check(const Genome& genome, const std::string& source) const;

 private:
  std::vector<std::string> muscle_names_;
  std::vector<opt::GeneBound> bounds_;
};

}  // namespace strider::genome
