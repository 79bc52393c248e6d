#pragma once
// Synthetic objectives over the 61-gene genome layout (gene 0: gait cycle
// time in [0.4, 0.8] s; genes 1..60: activation levels in [0, 1]), so the GA
// service can be tested and benchmarked without the simulator. All are
// maximised (fitness = -cost where the classic function is a cost).
//
// Each gene is first normalised to u in [0, 1] by its bounds; the optimum
// sits at u_i = c_i = 0.25 + 0.5 * frac(i * 0.618...) (off-centre, different
// per gene, so a GA that drifts to the middle of the box gains nothing).
//   sphere:    -sum (u_i - c_i)^2                       optimum 0
//   rastrigin: -sum (z^2 - 10 cos 2 pi z) - 10 n, z = 6.4 (u_i - c_i)   optimum 0
//   walker:    "distance in metres", deceptive like a falling gait: a broad
//              slope worth up to 3 at u = 1 - c (falling forward) and a narrow
//              peak worth 20 at u = c (RMS distance < 0.15 from c), optimum 20.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/core/result.hpp"
#include "common/objective/gene_bound.hpp"

namespace strider::opt {

inline constexpr int kSyntheticGeneCount = 61;

// Bounds of the 61-gene layout above.
std::vector<GeneBound> synthetic_genome_bounds();

enum class SyntheticKind { sphere, rastrigin, walker };

class SyntheticObjective {
 public:
  // "sphere", "rastrigin" or "walker"; anything else is a diagnostic listing them.
  static Result<SyntheticObjective> by_name(std::string_view name);
  static std::span<const std::string_view> names();

  std::string_view name() const;
  SyntheticKind kind() const { return kind_; }
  // Precondition: genes.size() == 61, inside synthetic_genome_bounds().
  double fitness(std::span<const double> genes) const;
  double optimum_fitness() const;
  // The genome where fitness() == optimum_fitness().
  std::vector<double> optimum_genes() const;

 private:
  explicit SyntheticObjective(SyntheticKind kind) : kind_(kind) {}
  SyntheticKind kind_;
};

}  // namespace strider::opt
