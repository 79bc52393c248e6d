#pragma once
// The checks every reported best gait carries (issue: a best is only worth
// quoting if it is the same gait at a finer step and not pinned to a
// cycle-time bound): its re-simulation at half the search step, and whether
// its cycle time sits on a bound.
#include <optional>
#include <string>
#include <vector>

#include "cli/json_output.hpp"
#include "cli/service_db.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/gait_quality.hpp"

namespace strider::cli {

struct GaitCheck {
  double half_dt_s = 0;
  bool half_step_fell = false;
  double half_step_distance_m = 0;
  std::optional<sim::BoundSide> binding;
  std::string binding_text;  // "upper cycle-time bound 0.8 s", or empty
};

// Re-simulates `genes` on `model` at half its search step. Nothing for a genome
// the model cannot run (wrong length: a synthetic objective's run).
inline std::optional<GaitCheck> check_gait(const CompiledModel& model, const std::vector<double>& genes) {
  const auto r = sim::resimulate_at_half_step(model, genes);
  if (!r.ok()) return std::nullopt;
  GaitCheck c;
  c.half_dt_s = r.value().dt_s;
  c.half_step_fell = r.value().fell;
  c.half_step_distance_m = r.value().distance_m;
  if (!genes.empty()) {
    c.binding = sim::cycle_time_bound_binding(model, genes[0]);
    if (c.binding) c.binding_text = sim::describe_binding(model, *c.binding);
  }
  return c;
}

// The same for a genome of a run in a server database (its model by hash).
inline std::optional<GaitCheck> check_gait(store::StoreReader& reader, const std::string& model_hash,
                                           const std::vector<double>& genes) {
  const auto xml = reader.model_xml(model_hash);
  if (!xml.ok() || !xml.value() || xml.value()->rfind("objective:", 0) == 0) return std::nullopt;
  const auto model = load_model_text(*xml.value(), "model " + model_hash);
  if (!model.ok()) return std::nullopt;
  return check_gait(model.value(), genes);
}

// "(0.0005 s): stays up, 12.9 m" and, when binding, "; cycle time on the ...".
inline std::string describe_result(const GaitCheck& c) {
  std::string s = "(" + service::fmt(c.half_dt_s, 3) + " s): " + (c.half_step_fell ? "falls" : "stays up") + ", " +
                  service::fmt(c.half_step_distance_m, 4) + " m";
  if (c.binding) s += "; cycle time on the " + c.binding_text + " (binding: widen it and search again)";
  return s;
}

// "  at half step (0.0005 s): stays up, 12.9 m[; ...]\n".
inline std::string describe(const GaitCheck& c) { return "  at half step " + describe_result(c) + "\n"; }

inline void add_json(Json& j, const std::optional<GaitCheck>& c) {
  if (!c) {
    j["half_step"] = nullptr;
    return;
  }
  Json h = Json::object();
  h["dt_s"] = json_number(c->half_dt_s);
  h["fell"] = c->half_step_fell;
  h["distance_m"] = json_number(c->half_step_distance_m);
  j["half_step"] = std::move(h);
  if (c->binding) j["cycle_time_bound_binding"] = c->binding == sim::BoundSide::kLower ? "lower" : "upper";
  else j["cycle_time_bound_binding"] = nullptr;
}

}  // namespace strider::cli
