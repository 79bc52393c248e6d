// strider-bench-sim: per-step cost of the full model (muscles on) against the
// bare chain (same bodies, joints with limits and ground contacts, muscles
// off), and the cost of one evaluation at the largest time step whose
// fitness is within 1% of a dt = 2.5e-5 s run (the fixed genome's, or, when
// that is chaotic, every one of an ensemble's). Early termination is off so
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

#include "common/core/rng.hpp"
#include "common/flags/flag_parser.hpp"
#include "common/genome/genome_file.hpp"
#include "common/genome/genome_layout.hpp"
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
  constexpr const char* kUsage = "usage: strider-bench-sim [MODEL [GENOME]]  (defaults: models/test-biped.*)\n";
  const auto parsed = strider::flags::positional_arguments(argc, argv, "strider-bench-sim", kUsage, 2);
  if (const int* status = std::get_if<int>(&parsed)) return *status;
  const auto& given = std::get<std::vector<std::string>>(parsed);
  const std::string model_path = given.size() > 0 ? given[0] : STRIDER_MODELS_DIR "/test-biped.xml";
  const std::string genome_path = given.size() > 1 ? given[1] : STRIDER_MODELS_DIR "/test-biped.genome";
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
  const std::vector<double> dts = {2e-3, 1e-3, 5e-4, 4e-4, 3e-4, 2.5e-4, 1e-4, 5e-5};
  // The largest dt such that it and every smaller dt tried are within 1%.
  double chosen = 0;
  for (double dt : dts) {
    o.dt_s = dt;
    const Timed t = timed_eval(m, g, o, 1);
    const double rel = std::fabs(t.result.fitness - reference) / std::fabs(reference);
    std::printf("fitness_at_dt_%g: %.6f (%.3f%% from reference%s; %.1f ms)\n", dt, t.result.fitness, 100 * rel,
                t.result.fell ? ", fell" : "", 1e3 * t.seconds);
    if (rel > 0.01) chosen = 0;
    else if (chosen == 0) chosen = dt;
  }

  // A fragile or falling gait is chaotic: its fitness at one dt says little
  // about convergence. So also over an ensemble of genomes drawn from a seed
  // and run as the optimiser runs them (early termination on): the median
  // relative deviation from their dt = 2.5e-5 fitness.
  const strider::genome::GenomeLayout layout(m);
  strider::Rng rng(20261212);
  std::vector<strider::genome::Genome> ensemble(16, strider::genome::Genome(layout.gene_count()));
  for (auto& genes : ensemble)
    for (std::size_t i = 0; i < genes.size(); ++i) genes[i] = rng.uniform(layout.bounds(i).lo, layout.bounds(i).hi);
  EvaluationOptions live;
  live.dt_s = 2.5e-5;
  std::vector<double> ref;
  for (const auto& genes : ensemble) ref.push_back(strider::sim::evaluate(m, genes, live).value().fitness);
  double chosen_ensemble = 0;  // largest dt with every genome within 1% there and below
  for (double dt : dts) {
    live.dt_s = dt;
    std::vector<double> dev;
    for (std::size_t k = 0; k < ensemble.size(); ++k)
      dev.push_back(std::fabs(strider::sim::evaluate(m, ensemble[k], live).value().fitness - ref[k]) / std::fabs(ref[k]));
    std::sort(dev.begin(), dev.end());
    std::printf("ensemble_median_deviation_at_dt_%g: %.3f%% (worst %.3f%%, %zu genomes)\n", dt,
                100 * 0.5 * (dev[dev.size() / 2 - 1] + dev[dev.size() / 2]), 100 * dev.back(), dev.size());
    if (dev.back() > 0.01) chosen_ensemble = 0;
    else if (chosen_ensemble == 0) chosen_ensemble = dt;
  }

  // Timing always simulates the fixed genome for the whole time limit.
  if (chosen != 0) {
    std::printf("converged_by: fixed genome within 1%% at this dt and every smaller one\n");
  } else if (chosen_ensemble != 0) {
    std::printf("converged_by: the fixed genome is chaotic (no dt within 1%%); every ensemble genome is within 1%% "
                "at this dt and every smaller one\n");
    chosen = chosen_ensemble;
  } else {
    std::printf("converged_by: nothing within 1%%; timing at dt 1e-4\n");
    chosen = 1e-4;
  }
  o.dt_s = chosen;
  const Timed eval = timed_eval(m, g, o, 5);
  std::printf("ms_per_eval: %.2f\n", 1e3 * eval.seconds);
  std::printf("dt_s: %g\n", chosen);
  std::printf("simulated_s: %g\n", eval.result.duration_s);
  return 0;
}
