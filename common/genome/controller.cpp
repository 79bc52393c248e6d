#include "common/genome/controller.hpp"

#include <cmath>

namespace strider::genome {

Controller::Controller(const CompiledModel& model, const Genome& genome)
    : cycle_time_s_(genome[GenomeLayout::cycle_time_gene()]),
      start_phase_(model.start_state ? model.start_state->phase : 0.0),
      muscles_(model.muscles.size()) {
  table_.resize(kPeriodsPerCycle * muscles_);
  for (std::size_t m = 0; m < muscles_; ++m) {
    const std::size_t mirror = model.muscles[m].mirror.value;
    for (std::size_t k = 0; k < kLevelsPerHalfCycle; ++k) {
      table_[k * muscles_ + m] = genome[GenomeLayout::level_gene(m, k)];
      table_[(k + kLevelsPerHalfCycle) * muscles_ + m] =
          genome[GenomeLayout::level_gene(mirror, k)];
    }
  }
}

std::size_t Controller::period(double t_s) const {
  const double cycles = (t_s > 0 ? t_s / cycle_time_s_ : 0.0) + start_phase_;
  double phase = (cycles - std::floor(cycles)) * static_cast<double>(kPeriodsPerCycle);
  auto p = static_cast<std::size_t>(phase);
  return p < kPeriodsPerCycle ? p : kPeriodsPerCycle - 1;
}

}  // namespace strider::genome
