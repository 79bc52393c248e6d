#pragma once
// A run's variant of a model: the same model file with some evaluation
// settings replaced (search time step, robust start speeds, cycle-time
// bounds) or a start state given (gait morphing). The variant is an ordinary model file with its own content hash,
// so clients fetch it by hash like any model and a verifying client cannot
// evaluate under other settings than the run's. Each replaced value is
// recorded as a provenance item naming the setting and the base model.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/core/result.hpp"
#include "common/model/model.hpp"

namespace strider {

struct ModelVariant {
  std::optional<double> dt_s;                               // <world dt_s>
  std::optional<std::vector<double>> start_speed_factors;   // <evaluation>
  std::optional<std::vector<double>> step_factors;          // <evaluation>
  std::optional<double> fall_penalty_fraction;              // <evaluation>
  std::optional<double> good_quality_distance_m;            // <evaluation>
  std::optional<double> cycle_time_min_s, cycle_time_max_s; // <genome>
  std::optional<StartState> start_state;                    // <start_state>, replacing any the base has
  std::string start_state_note;  // where the state comes from, e.g. "end of cycle 7 of genome ..."
  std::string reason;  // e.g. "strider run create --dt 0.001", for the provenance notes

  bool empty() const { return !dt_s && !start_speed_factors && !step_factors && !fall_penalty_fraction && !good_quality_distance_m && !cycle_time_min_s && !cycle_time_max_s && !start_state; }
};

// The variant's model text, compiled to check it. The base must be a valid
// model; the result's diagnostics name the setting that made it invalid.
Result<CompiledModel> make_model_variant(const CompiledModel& base, const ModelVariant& variant);
// The variant's text only, not compiled (it may be invalid: tests, tools).
Result<std::string> model_variant_text(const CompiledModel& base, const ModelVariant& variant);

// Start speed factors 1 - e, 1, 1 + e for a robustness e in (0, 0.5].
std::vector<double> robust_start_speed_factors(double e);

}  // namespace strider
