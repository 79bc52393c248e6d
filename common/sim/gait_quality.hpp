#pragma once
// What makes a gait count: the method's "good quality" rule and the test of
// whether a cycle-time bound, rather than the body, limited the best gait.
#include <optional>
#include <string>

#include "common/model/model.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::sim {

// The method's rule for a run worth building on: no fall within the time
// limit, no divergence, and at least the model's bar covered (15 m, the
// method's, unless the model sets <evaluation good_quality_distance_m>).
bool good_quality(const CompiledModel& model, const EvaluationResult& r);
// The rule as output states it: "no fall, at least 15 m".
std::string describe_good_quality(const CompiledModel& model);

// A best gait whose cycle time lies within this fraction of a bound's value
// sits on that bound: the bound, not the model, may be what limits it.
inline constexpr double kBindingFraction = 0.03;
// The rule for widening a binding bound: once a good-quality best sits on
// a bound, move that bound out by this factor (upper x 1.25, lower / 1.25)
// and search on from the best, until the best sits inside.
inline constexpr double kWidenFactor = 1.25;

enum class BoundSide { kLower, kUpper };
std::optional<BoundSide> cycle_time_bound_binding(const CompiledModel& model, double cycle_time_s);
// The model with that bound moved out by the rule (lower / kWidenFactor,
// upper x kWidenFactor), recorded as a provenance item giving `reason`.
Result<CompiledModel> widen_cycle_time_bound(const CompiledModel& model, BoundSide side, const std::string& reason);

// The genome re-simulated from the nominal start at half the model's
// search step (the finest step its evaluation uses): a gait that is still
// the same gait at a finer step is not an artefact of the integrator.
Result<EvaluationResult> resimulate_at_half_step(const CompiledModel& model, const genome::Genome& genes);
// The genome from the nominal start, once, at step dt_s.
Result<EvaluationResult> resimulate_at_step(const CompiledModel& model, const genome::Genome& genes, double dt_s);

// "upper bound 0.8 s" etc., for output.
std::string describe_binding(const CompiledModel& model, BoundSide side);

}  // namespace strider::sim
