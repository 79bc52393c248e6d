#pragma once
// A simulated gait's metrics as JSON: the one list of keys that
// `strider simulate --json` and a campaign record's "resimulated" share; the
// reported metrics (common/core/reported_metrics.hpp) under their names.
#include "cli/json_output.hpp"
#include "common/core/reported_metrics.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::cli {

inline Json gait_metrics_json(const sim::EvaluationResult& e) {
  Json m = Json::object();
  m["fitness"] = json_number(e.fitness);
  m["fell"] = e.fell;
  m["distance_m"] = json_number(e.distance_m);
#define STRIDER_METRIC_JSON(name) m[#name] = json_number(e.name);
  STRIDER_REPORTED_METRICS(STRIDER_METRIC_JSON)
#undef STRIDER_METRIC_JSON
  m["leg_length_m"] = json_number(e.leg_length_m);
  m["relative_stride"] = json_number(e.relative_stride);
  m["froude"] = json_number(e.froude);
  m["duty_factor"] = json_number(e.duty_factor);
  m["energy_guard_ratio"] = json_number(e.energy_guard_ratio);
  m["whole_cycles"] = static_cast<long long>(e.whole_cycles);
  m["dt_s"] = json_number(e.dt_s);
  return m;
}

}  // namespace strider::cli
