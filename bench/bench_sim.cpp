// strider-bench-sim: per-step cost of the full model (muscles on) against the
// bare chain (same bodies, hinges, plane constraints and contacts, muscles
// off), and the cost of one evaluation at the largest time step whose
// fitness is within 1% of a dt = 2.5e-5 s run. Early termination is off so
// every evaluation simulates the whole time limit. Prints "name: value"
// lines; timings are the minimum of several repeats (the machine is shared).
//
// usage: strider-bench-sim [MODEL [GENOME]]  (defaults: models/test-biped.*)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/genome/genome_file.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"

namespace {

using strider::sim::EvaluationOptions;
using strider::sim::EvaluationResult;

struct Timed {
  EvaluationResult result;
  double seconds = 0;
};

Timed timed_eval(const strider::CompiledModel& m, const strider::genome::Genome& g,
                 const EvaluationOptions& o, int repeats) {
  Timed best;
  best.seconds = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = strider::sim::evaluate(m, g, o);
    const auto t1 = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(t1 - t0).count();
    if (s < best.seconds) best = {std::move(r).value(), s};
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string model_path = argc > 1 ? argv[1] : STRIDER_MODELS_DIR "/test-biped.xml";
  const std::string genome_path = argc > 2 ? argv[2] : STRIDER_MODELS_DIR "/test-biped.genome";
  const auto model = strider::load_model_file(model_path);
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", strider::to_string(model.errors()).c_str());
    return 1;
  }
  const auto genome = strider::genome::load_genome_file(genome_path);
  if (!genome.ok()) {
    std::fprintf(stderr, "%s\n", strider::to_string(genome.errors()).c_str());
    return 1;
  }
  const auto& m = model.value();
  const auto& g = genome.value();
  std::printf("model: %s\n", model_path.c_str());
  std::printf("genome: %s\n", genome_path.c_str());

  EvaluationOptions o;
  o.early_termination = false;
  o.dt_s = 1e-4;
  o.muscles_enabled = true;
  const Timed full = timed_eval(m, g, o, 5);
  o.muscles_enabled = false;
  const Timed bare = timed_eval(m, g, o, 5);
  const double full_ns = 1e9 * full.seconds / static_cast<double>(full.result.steps);
  const double bare_ns = 1e9 * bare.seconds / static_cast<double>(bare.result.steps);
  std::printf("ns_per_step_full: %.0f\n", full_ns);
  std::printf("ns_per_step_bare: %.0f\n", bare_ns);
  std::printf("ratio_full_to_bare: %.3f\n", full_ns / bare_ns);

  o.muscles_enabled = true;
  o.dt_s = 2.5e-5;
  const double reference = strider::sim::evaluate(m, g, o).value().fitness;
  std::printf("fitness_at_dt_2.5e-05: %.6f\n", reference);
  // The largest dt such that it and every smaller dt tried are within 1%.
  double chosen = 0;
  for (double dt : {2e-3, 1e-3, 5e-4, 2.5e-4, 1e-4, 5e-5}) {
    o.dt_s = dt;
    const auto r = strider::sim::evaluate(m, g, o).value();
    const double rel = std::fabs(r.fitness - reference) / std::fabs(reference);
    std::printf("fitness_at_dt_%g: %.6f (%.3f%% from reference%s)\n", dt, r.fitness, 100 * rel,
                r.fell ? ", fell" : "");
    if (rel > 0.01) chosen = 0;
    else if (chosen == 0) chosen = dt;
  }
  if (chosen == 0) {
    std::printf("converged: none within 1%%\n");
    chosen = 1e-4;
  }
  o.dt_s = chosen;
  const Timed eval = timed_eval(m, g, o, 5);
  std::printf("ms_per_eval: %.2f\n", 1e3 * eval.seconds);
  std::printf("dt_s: %g\n", chosen);
  std::printf("simulated_s: %g\n", eval.result.duration_s);
  return 0;
}
