#include "common/sim/gait_morph.hpp"

#include <cmath>
#include <cstdio>

#include "common/model/model_variant.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::sim {

Result<MorphedModel> morph_model(const CompiledModel& model, const genome::Genome& genes,
                                 const std::string& genome_label, std::size_t cycles_back) {
  auto fail = [&](const std::string& why) {
    return Result<MorphedModel>::failure(Diagnostic{genome_label, 0, "", "", "cannot morph model " + model.name + ": " + why});
  };
  const genome::GenomeLayout layout(model);
  if (Diagnostics d = layout.check(genes, genome_label); !d.empty()) return d;
  const double cycle_s = genes[genome::GenomeLayout::cycle_time_gene()];
  const double phase0 = model.start_state ? model.start_state->phase : 0.0;
  // The last cycle boundary within the time limit, at a step of the run.
  const double dt = model.world.dt_s;
  const auto total_steps = std::llround(model.world.time_limit_s / dt);
  const auto end_step = [&](std::size_t cycle) {
    return std::llround((static_cast<double>(cycle) - phase0) * cycle_s / dt);
  };
  auto k = static_cast<std::size_t>(std::floor(model.world.time_limit_s / cycle_s + phase0));
  while (k > 0 && end_step(k) > total_steps) --k;
  if (k <= cycles_back) return fail("the run has " + std::to_string(k) + " whole cycles, not " + std::to_string(cycles_back + 1));

  // From the last whole cycle back: a cycle end whose state is not a valid
  // start (ODE lets a joint drift apart at an impact, or a foot sink) is
  // skipped, not counted as one of the cycles_back.
  std::size_t fitting = 0;
  std::string skipped;  // for the provenance note
  for (std::size_t cycle = k; cycle >= 1; --cycle) {
    if (end_step(cycle) < 1) break;
    // One run at the model's own step and start speed (the state must be
    // the gait's, not a robustness probe's), to the time limit: the gait
    // must stay up over all of it.
    EvaluationOptions options;
    options.start_speed_factors = {1.0};
    options.step_factors = {1.0};
    options.capture_at_cycle = cycle;
    const auto captured = evaluate(model, genes, options, genome_label);
    if (!captured.ok()) return Result<MorphedModel>(captured.errors());
    const EvaluationResult& run = captured.value();
    if (run.diverged) return fail("the gait diverges (" + run.diverged_reason + ")");
    if (run.fell)
      return fail("the gait falls at t = " + std::to_string(run.fall_time_s) + " s (" + run.fall_reason + ")");
    if (!run.captured) return fail("no state at the end of cycle " + std::to_string(cycle));
    StartState state = *run.captured;
    const double x0 = state.bodies[model.trunk.value].com_m.x();
    for (BodyStart& b : state.bodies) b.com_m.x() -= x0;

    char note[256];
    std::snprintf(note, sizeof note,
                  "the state at the end of whole cycle %zu (t = %.6g s, cycle time %.6g s) of genome %s", cycle,
                  run.captured_time_s, run.cycle_time_s, genome_label.c_str());
    ModelVariant v;
    v.reason = "gait morphing";
    v.start_state = std::move(state);
    v.start_state_note = note + skipped;
    auto morphed = make_model_variant(model, v);
    if (!morphed.ok()) {
      skipped += "; the end of whole cycle " + std::to_string(cycle) + " was skipped (" +
                 morphed.errors().front().message + ")";
      continue;
    }
    if (fitting++ < cycles_back) continue;
    MorphedModel out;
    out.model = std::move(morphed).value();
    out.cycle = cycle;
    out.time_s = run.captured_time_s;
    out.distance_m = run.distance_m;
    out.skipped = skipped.empty() ? "" : skipped.substr(2);
    return out;
  }
  return fail("the run has " + std::to_string(k) + " whole cycles, " + std::to_string(fitting) +
              " of whose ends are a valid start, not " + std::to_string(cycles_back + 1) + skipped);
}

}  // namespace strider::sim
