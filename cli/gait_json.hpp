#pragma once
// A simulated gait's metrics as JSON: the one list of keys that
// `strider simulate --json` and a campaign record's "resimulated" share.
#include "cli/json_output.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::cli {

inline Json gait_metrics_json(const sim::EvaluationResult& e) {
  Json m = Json::object();
  m["fitness"] = json_number(e.fitness);
  m["fell"] = e.fell;
  m["distance_m"] = json_number(e.distance_m);
  m["speed_m_s"] = json_number(e.speed_m_s);
  m["cycle_time_s"] = json_number(e.cycle_time_s);
  m["stride_length_m"] = json_number(e.stride_length_m);
  m["leg_length_m"] = json_number(e.leg_length_m);
  m["relative_stride"] = json_number(e.relative_stride);
  m["froude"] = json_number(e.froude);
  m["duty_factor"] = json_number(e.duty_factor);
  m["metabolic_energy_j"] = json_number(e.metabolic_energy_j);
  m["mechanical_energy_j"] = json_number(e.mechanical_energy_j);
  m["energy_guard_ratio"] = json_number(e.energy_guard_ratio);
  m["whole_cycles"] = static_cast<long long>(e.whole_cycles);
  m["dt_s"] = json_number(e.dt_s);
  return m;
}

}  // namespace strider::cli
