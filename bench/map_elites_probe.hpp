#pragma once
// A probe, not a server optimiser: MAP-Elites (Mouret & Clune 2015) for
// phase 1, to test whether keeping gaits apart by behaviour lets a seed
// reach a good-quality gait where the GA's population settles on one steady
// gait at about the start speed (docs/optimiser.md "Phase 1").
//
// The archive is a grid over two behaviours: the cycle time (8 bins over its
// bounds) and the trunk's speed over the last second of the run (10 bins
// over 0 .. 2 x the start speed), so a gait still speeding up at the end
// keeps its cell even while a steadier gait covers more distance. Each cell
// keeps its fittest genome. Children are bred from the archive with the GA's
// own operators (tournament of 3 among the elites, uniform crossover with
// probability 0.9, Gaussian mutation 0.05 per gene, sigma 0.1 of the range,
// reflected at the bounds), a batch at a time, so the comparison with the GA
// isolates the archive. The first batch is uniform in the bounds.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "common/core/rng.hpp"
#include "common/model/model.hpp"
#include "common/objective/gene_bound.hpp"
#include "common/sim/evaluation.hpp"
#include "server/opt/ga_operators.hpp"

namespace strider::bench {

inline constexpr int kCycleBins = 8;
inline constexpr int kLateSpeedBins = 10;
inline constexpr double kLateWindowS = 1.0;  // "the last second"
inline constexpr double kFrameIntervalS = 0.25;

// The trunk's mean speed over the last kLateWindowS of the run (to its fall
// or its time limit), from the frames every kFrameIntervalS; the whole run's
// mean if it was shorter.
inline double late_speed_m_s(const sim::EvaluationResult& r) {
  const auto& cols = r.kinematics.columns;
  const auto col = static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "trunk_com_x") - cols.begin());
  const auto& f = r.kinematics.frames;
  if (col >= cols.size() || f.size() < 2) return 0;
  const double t_end = f.back().time_s;
  std::size_t from = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i].time_s <= t_end - kLateWindowS + 1e-9) from = i;
  const double dt = t_end - f[from].time_s;
  return dt > 0 ? (f.back().values[col] - f[from].values[col]) / dt : 0;
}

struct ArchiveOutcome {
  long long evaluations = 0;
  std::optional<long long> evals_to_good_quality;
  double wall_to_good_quality_s = 0;
  std::optional<sim::EvaluationResult> best;
  std::vector<double> best_genes;
  std::size_t cells_filled = 0;
};

// Runs until `budget` evaluations; on_progress(evaluations, best) after each
// evaluation; elapsed_s() for the wall clock.
inline ArchiveOutcome run_map_elites(const CompiledModel& model, const std::vector<opt::GeneBound>& bounds,
                                     std::uint64_t seed, long long budget, int batch, int threads,
                                     const std::function<bool(const sim::EvaluationResult&)>& good_quality,
                                     const std::function<void(long long, const sim::EvaluationResult&)>& on_progress,
                                     const std::function<double()>& elapsed_s) {
  struct Elite {
    std::vector<double> genes;
    double fitness = 0;
  };
  std::map<std::pair<int, int>, Elite> archive;  // ordered: draws do not depend on hashing
  Rng rng(seed);
  sim::EvaluationOptions options;
  options.kinematics_interval_s = kFrameIntervalS;
  const double c_lo = model.genome.cycle_time_min_s, c_hi = model.genome.cycle_time_max_s;
  const double v_hi = 2 * model.trunk_speed_m_s;
  auto bin = [](double x, double lo, double hi, int n) {
    const int b = static_cast<int>(std::floor((x - lo) / (hi - lo) * n));
    return std::clamp(b, 0, n - 1);
  };
  ArchiveOutcome out;
  while (out.evaluations < budget) {
    std::vector<std::vector<double>> children(static_cast<std::size_t>(batch));
    std::vector<const Elite*> elites;
    std::vector<double> fitness;
    for (const auto& [cell, e] : archive) {
      elites.push_back(&e);
      fitness.push_back(e.fitness);
    }
    for (auto& c : children) {
      if (elites.empty()) {
        for (const auto& b : bounds) c.push_back(rng.uniform(b.lo, b.hi));
        continue;
      }
      c = elites[opt::tournament_select(fitness, 3, rng)]->genes;
      if (rng.uniform01() < 0.9) {
        std::vector<double> other = elites[opt::tournament_select(fitness, 3, rng)]->genes;
        opt::uniform_crossover(c, other, rng);
      }
      opt::gaussian_mutate(c, bounds, 0.05, 0.1, opt::BoundaryMode::reflect, rng);
    }
    std::vector<sim::EvaluationResult> results(children.size());
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t i; (i = next.fetch_add(1)) < children.size();) {
        auto r = sim::evaluate(model, children[i], options);
        if (r.ok()) {
          results[i] = std::move(r).value();
        } else {
          results[i].fitness = -1e9;
          results[i].fell = true;
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    for (std::size_t k = 0; k < children.size() && out.evaluations < budget; ++k) {
      const sim::EvaluationResult& r = results[k];
      ++out.evaluations;
      if (!out.evals_to_good_quality && good_quality(r)) {
        out.evals_to_good_quality = out.evaluations;
        out.wall_to_good_quality_s = elapsed_s();
      }
      if (!out.best || r.fitness > out.best->fitness) {
        out.best = r;
        out.best->kinematics = {};
        out.best_genes = children[k];
      }
      const std::pair<int, int> cell{bin(children[k].front(), c_lo, c_hi, kCycleBins),
                                     bin(late_speed_m_s(r), 0, v_hi, kLateSpeedBins)};
      auto it = archive.find(cell);
      if (it == archive.end() || r.fitness > it->second.fitness) archive[cell] = Elite{children[k], r.fitness};
      on_progress(out.evaluations, *out.best);
    }
  }
  out.cells_filled = archive.size();
  return out;
}

}  // namespace strider::bench
