#pragma once
// The report's robustness probes of a top gait (docs/report.md "Probes"):
// five re-simulations from the model's start, each changing one thing the
// search never varied, that a gait of the body rather than of the
// integrator or of one exact start should survive. A probe passes when the
// run stays up (no fall, no divergence) for its whole time limit.
#include <string>
#include <vector>

#include "common/model/model.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::cli {

struct ProbeSpec {
  std::string name;         // "half-step"
  std::string description;  // for the CSV and the docs
  double step_factor = 1;   // of the finest search step
  double start_speed_factor = 1;
  double time_limit_factor = 1;
};

// The fixed set. The step probes halve and quarter the finest step the
// search evaluated (a robust-step round's fitness already covers 1 and 0.5 of
// its step); the others run at that finest step.
inline const std::vector<ProbeSpec>& probe_specs() {
  static const std::vector<ProbeSpec> specs{
      {"half-step", "half the finest search step", 0.5, 1, 1},
      {"quarter-step", "a quarter of the finest search step", 0.25, 1, 1},
      {"start-speed-0.99", "every start velocity x0.99", 1, 0.99, 1},
      {"start-speed-1.01", "every start velocity x1.01", 1, 1.01, 1},
      {"time-limit-x2", "the time limit doubled", 1, 1, 2},
  };
  return specs;
}

struct ProbeOutcome {
  ProbeSpec spec;
  double dt_s = 0, time_limit_s = 0;
  bool ran = false;       // false: the probe could not be run for this model (why: `detail`)
  bool stayed_up = false;
  double distance_m = 0, fall_time_s = 0;
  std::string detail;     // the fall or divergence reason, or why it did not run
};

inline std::vector<ProbeOutcome> run_probes(const CompiledModel& model, const std::vector<double>& genes) {
  const double finest_dt_s = model.evaluation.finest_dt_s(model.world.dt_s);
  std::vector<ProbeOutcome> out;
  for (const ProbeSpec& p : probe_specs()) {
    ProbeOutcome o;
    o.spec = p;
    o.dt_s = finest_dt_s * p.step_factor;
    o.time_limit_s = model.world.time_limit_s * p.time_limit_factor;
    sim::EvaluationOptions e;
    e.dt_s = o.dt_s;
    e.time_limit_s = o.time_limit_s;
    e.start_speed_factors = {p.start_speed_factor};
    e.step_factors = {1.0};
    const auto r = sim::evaluate(model, genes, e);
    if (!r.ok()) {
      o.detail = "not run: " + to_string(r.errors());
    } else {
      o.ran = true;
      o.stayed_up = !r.value().fell && !r.value().diverged;
      o.distance_m = r.value().distance_m;
      o.fall_time_s = r.value().fell ? r.value().fall_time_s : 0;
      o.detail = r.value().diverged ? r.value().diverged_reason : r.value().fall_reason;
    }
    out.push_back(std::move(o));
  }
  return out;
}

inline int probes_passed(const std::vector<ProbeOutcome>& probes) {
  int n = 0;
  for (const auto& p : probes) n += p.ran && p.stayed_up ? 1 : 0;
  return n;
}

inline int probes_ran(const std::vector<ProbeOutcome>& probes) {
  int n = 0;
  for (const auto& p : probes) n += p.ran ? 1 : 0;
  return n;
}

}  // namespace strider::cli
