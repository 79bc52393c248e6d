#include "common/sim/gait_quality.hpp"

#include <cmath>
#include <cstdio>

#include "common/model/model_variant.hpp"

namespace strider::sim {

bool good_quality(const CompiledModel& model, const EvaluationResult& r) {
  return !r.fell && !r.diverged && r.distance_m >= model.evaluation.good_quality_distance_m;
}

std::string describe_good_quality(const CompiledModel& model) {
  char text[64];
  std::snprintf(text, sizeof text, "no fall, at least %g m", model.evaluation.good_quality_distance_m);
  return text;
}

std::optional<BoundSide> cycle_time_bound_binding(const CompiledModel& model, double cycle_time_s) {
  const double lo = model.genome.cycle_time_min_s, hi = model.genome.cycle_time_max_s;
  if (cycle_time_s <= lo * (1 + kBindingFraction)) return BoundSide::kLower;
  if (cycle_time_s >= hi * (1 - kBindingFraction)) return BoundSide::kUpper;
  return std::nullopt;
}

Result<EvaluationResult> resimulate_at_step(const CompiledModel& model, const genome::Genome& genes, double dt_s) {
  EvaluationOptions o;
  o.dt_s = dt_s;
  o.start_speed_factors = {1.0};
  o.step_factors = {1.0};
  return evaluate(model, genes, o);
}

Result<EvaluationResult> resimulate_at_half_step(const CompiledModel& model, const genome::Genome& genes) {
  return resimulate_at_step(model, genes, model.evaluation.finest_dt_s(model.world.dt_s) / 2);
}

Result<CompiledModel> widen_cycle_time_bound(const CompiledModel& model, BoundSide side, const std::string& reason) {
  ModelVariant w;
  w.reason = reason;
  if (side == BoundSide::kLower) w.cycle_time_min_s = model.genome.cycle_time_min_s / kWidenFactor;
  else w.cycle_time_max_s = model.genome.cycle_time_max_s * kWidenFactor;
  return make_model_variant(model, w);
}

std::string describe_binding(const CompiledModel& model, BoundSide side) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s cycle-time bound %.4g s", side == BoundSide::kLower ? "lower" : "upper",
                side == BoundSide::kLower ? model.genome.cycle_time_min_s : model.genome.cycle_time_max_s);
  return buf;
}

}  // namespace strider::sim
