#pragma once
// What a model text must do, however extreme its numbers: load with
// diagnostics, or simulate a short run that ends with finite numbers and
// no faster than any start the limits allow. A crash or an ODE assertion
// ends the process (the caller's test or fuzzer reports it).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "common/core/rng.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/model/plausibility_limits.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::test {

inline constexpr double kProbeSteps = 200;

// nullopt when fine, else what went wrong.
inline std::optional<std::string> probe_model_text(std::string_view text) {
  const auto loaded = load_model_text(text, "mutant.xml");
  if (!loaded.ok()) return std::nullopt;
  const CompiledModel& m = loaded.value();
  Rng rng(7);
  genome::Genome genome;
  const genome::GenomeLayout layout(m);
  for (const auto& b : layout.all_bounds()) genome.push_back(rng.uniform(b.lo, b.hi));
  sim::EvaluationOptions o;
  o.time_limit_s = std::min(m.world.time_limit_s, kProbeSteps * m.world.dt_s);
  const auto r = sim::evaluate(m, genome, o);
  if (!r.ok()) return "evaluation refused a model that loaded: " + to_string(r.errors());
  const sim::EvaluationResult& e = r.value();
  if (!std::isfinite(e.fitness) || !std::isfinite(e.distance_m) || !std::isfinite(e.metabolic_energy_j) ||
      !std::isfinite(e.mechanical_energy_j))
    return "non-finite result";
  // The start is at most Froude 100 (limits), i.e. 10 sqrt(g0 h), at up
  // to twice the speed; the muscles may add some.
  const double fastest_m_s = 2 * 10 * std::sqrt(limits::kStandardGravity_m_s2 * m.leg_length_m);
  const double bound_m = 2 * fastest_m_s * e.duration_s + m.leg_length_m;
  if (!(std::fabs(e.distance_m) <= bound_m))
    return "distance " + std::to_string(e.distance_m) + " m in " + std::to_string(e.duration_s) +
           " s is beyond " + std::to_string(bound_m) + " m";
  return std::nullopt;
}

}  // namespace strider::test
