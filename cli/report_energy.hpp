#pragma once
// The report's energies per metre of a top gait, from one re-simulation at
// an eighth of the finest search step. Metabolic energy converges in the
// step within 1-3 %, but net muscle work (the small difference of large
// concentric and eccentric work) does not: at the search steps (1 and
// 0.5 ms) the integration supplies energy, so it reads low or negative
// (results/README.md "Step convergence"). At an eighth it was within 2-11 %
// of the value at half that step (the Dromaius, Homo and Tyrannosaurus top
// gaits). A run that falls ends there; its energies are per metre of the
// distance it covered.
#include <vector>

#include "common/core/result.hpp"
#include "common/model/model.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::cli {

inline constexpr double kEnergyStepFactor = 0.125;  // of the finest search step

struct EnergyRun {
  double dt_s = 0, distance_m = 0, metabolic_energy_j = 0, mechanical_energy_j = 0;
  double fall_time_s = 0;  // 0: it stayed up
  double metabolic_per_m() const { return metabolic_energy_j / distance_m; }
  double net_work_per_m() const { return mechanical_energy_j / distance_m; }
};

inline Result<EnergyRun> run_energy(const CompiledModel& model, const std::vector<double>& genes) {
  sim::EvaluationOptions e;
  e.dt_s = model.evaluation.finest_dt_s(model.world.dt_s) * kEnergyStepFactor;
  e.step_factors = {1.0};
  e.start_speed_factors = {1.0};
  const auto r = sim::evaluate(model, genes, e);
  if (!r.ok()) return Result<EnergyRun>(r.errors());
  EnergyRun out;
  out.dt_s = e.dt_s;
  out.distance_m = r.value().distance_m;
  out.metabolic_energy_j = r.value().metabolic_energy_j;
  out.mechanical_energy_j = r.value().mechanical_energy_j;
  out.fall_time_s = r.value().fell ? r.value().fall_time_s : 0;
  return out;
}

}  // namespace strider::cli
