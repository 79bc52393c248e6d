#include "common/genome/genome_layout.hpp"

#include <cmath>

#include "common/core/exact_number.hpp"

namespace strider::genome {

GenomeLayout::GenomeLayout(const CompiledModel& model) {
  muscle_names_.reserve(model.muscles.size());
  for (const auto& m : model.muscles) muscle_names_.push_back(m.name);
  bounds_.reserve(1 + kLevelsPerHalfCycle * model.muscles.size());
  bounds_.push_back({model.genome.cycle_time_min_s, model.genome.cycle_time_max_s});
  for (std::size_t i = 0; i < kLevelsPerHalfCycle * model.muscles.size(); ++i)
    bounds_.push_back({model.genome.activation_min, model.genome.activation_max});
}

std::string GenomeLayout::describe(std::size_t gene) const {
  if (gene == 0) return "cycle time";
  const std::size_t m = (gene - 1) / kLevelsPerHalfCycle;
  const std::size_t k = (gene - 1) % kLevelsPerHalfCycle;
  return muscle_names_[m] + " level " + std::to_string(k);
}

Diagnostics GenomeLayout::check(const Genome& genome, const std::string& source) const {
  Diagnostics out;
  auto add = [&](std::string message) {
    Diagnostic d;
    d.file = source;
    d.message = std::move(message);
    out.push_back(std::move(d));
  };
  if (genome.size() != gene_count()) {
    add("genome has " + std::to_string(genome.size()) + " genes; the model needs " +
        std::to_string(gene_count()) + " (1 cycle time + " +
        std::to_string(kLevelsPerHalfCycle) + " levels x " + std::to_string(muscle_count()) +
        " muscles)");
    return out;
  }
  for (std::size_t i = 0; i < genome.size(); ++i) {
    const double g = genome[i];
    const std::string what = "gene " + std::to_string(i) + " (" + describe(i) + ") = " +
                             exact_number(g);
    if (!std::isfinite(g)) {
      add(what + " is not a finite number");
    } else if (g < bounds_[i].lo) {
      add(what + " is below the bound " + exact_number(bounds_[i].lo));
    } else if (g > bounds_[i].hi) {
      add(what + " is above the bound " + exact_number(bounds_[i].hi));
    }
  }
  return out;
}

}  // namespace strider::genome
