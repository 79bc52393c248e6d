#include "common/objective/synthetic_objective.hpp"

#include <array>
#include <cassert>
#include <cmath>
#include <numbers>

namespace strider::opt {
namespace {

constexpr std::array<std::string_view, 3> kNames = {"sphere", "rastrigin", "walker"};

double target(std::size_t i) {
  const double x = static_cast<double>(i) * 0.6180339887498949;
  return 0.25 + 0.5 * (x - std::floor(x));
}

}  // namespace

std::vector<GeneBound> synthetic_genome_bounds() {
  std::vector<GeneBound> b(kSyntheticGeneCount, GeneBound{0.0, 1.0});
  b[0] = GeneBound{0.4, 0.8};
  return b;
}

Result<SyntheticObjective> SyntheticObjective::by_name(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (name == kNames[i]) return SyntheticObjective(static_cast<SyntheticKind>(i));
  return Result<SyntheticObjective>::failure(Diagnostic{
      "objective", 0, "", "", "unknown synthetic objective '" + std::string(name) + "' (known: sphere, rastrigin, walker)"});
}

std::span<const std::string_view> SyntheticObjective::names() { return kNames; }

std::string_view SyntheticObjective::name() const { return kNames[static_cast<std::size_t>(kind_)]; }

double SyntheticObjective::fitness(std::span<const double> genes) const {
  assert(genes.size() == kSyntheticGeneCount);
  static const std::vector<GeneBound> bounds = synthetic_genome_bounds();
  const double n = static_cast<double>(genes.size());
  double sum = 0.0, to_fall = 0.0;
  for (std::size_t i = 0; i < genes.size(); ++i) {
    const double u = (genes[i] - bounds[i].lo) / bounds[i].range();
    const double d = u - target(i);
    switch (kind_) {
      case SyntheticKind::sphere: sum += d * d; break;
      case SyntheticKind::rastrigin: {
        const double z = 6.4 * d;
        sum += z * z - 10.0 * std::cos(2.0 * std::numbers::pi * z);
        break;
      }
      case SyntheticKind::walker: {
        sum += d * d;
        const double f = u - (1.0 - target(i));
        to_fall += f * f;
        break;
      }
    }
  }
  switch (kind_) {
    case SyntheticKind::sphere: return -sum;
    case SyntheticKind::rastrigin: return -(sum + 10.0 * n);
    case SyntheticKind::walker: {
      const double fall = 3.0 * (1.0 - std::sqrt(to_fall / n));
      const double run = 20.0 * std::max(0.0, 1.0 - std::sqrt(sum / n) / 0.15);
      return std::max(fall, run);
    }
  }
  return 0.0;
}

double SyntheticObjective::optimum_fitness() const { return kind_ == SyntheticKind::walker ? 20.0 : 0.0; }

std::vector<double> SyntheticObjective::optimum_genes() const {
  const auto bounds = synthetic_genome_bounds();
  std::vector<double> g(bounds.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = bounds[i].lo + target(i) * bounds[i].range();
  return g;
}

}  // namespace strider::opt
