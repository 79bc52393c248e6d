// strider-bench-search: how cheaply an optimiser finds a good-quality gait.
// For each seed it drives the optimiser (the same ask/tell code the server
// runs) with in-process evaluation on all cores, on the species model with
// the run settings a `strider run create` would give it (search step,
// robust start speeds), until the evaluation budget is spent or the
// optimiser is done. Good quality (the method's rule): no fall within the
// time limit and at least 15 m covered. The best gait is then re-simulated
// at half the search step, and its cycle time checked against the bounds.
// Prints "name: value" lines: one block per seed, then the summary.
//
// usage: strider-bench-search [--optimiser ga|cmaes] [--species homo] [--seeds 1-5]
//          [--budget 50000] [--population 0] [--robust 0] [--step-robust 0|1] [--dt 0.001]
//          [--widen 0] [--fall-penalty 0] [--stall 0] [--tries 1] [--centre 0] [--threads N]
//          [--models DIR] [--model FILE] [--from GENOME] [--sigma0 F] [--params TEXT] [--out DIR]
//          [--then ga|cmaes --then-at EVALS --then-params TEXT]
//
// --params TEXT: more of the optimiser's parameters in its text form, lines
// separated by ';', e.g. --params 'crossover = blend;mutation_probability = 0.1'.
//
// --then KIND --then-at EVALS [--then-params TEXT]: a hybrid search. At the
// first generation boundary after EVALS evaluations the seed's optimiser is
// replaced by a new one of KIND (parameters TEXT, as --params) whose first
// genome (CMA-ES: first mean) is the best so far, e.g. a GA to find upright
// gaits, then CMA-ES as a local climber around the best of them.
//
// --model FILE: search on this model file instead of DIR/SPECIES.xml, e.g. a
// campaign round's model (results/homo/rounds/round-02.xml) to measure a
// gait-morphing round; --from GENOME: the first genome (CMA-ES: the first
// mean), e.g. the previous round's best; --sigma0 F: CMA-ES's initial step
// size as a fraction of every gene's range (a local search around --from).
//
// --out DIR: writes DIR/seed-N.genome and DIR/seed-N.xml (the model the best
// ran on, widened bounds included) for every seed; DIR is made if missing.
//
// --stall G --tries K: the method's repeat rule. A GA run stops once its
// best improved by no more than 0.1 % over G generations (GaParams stall);
// CMA-ES stops by its own criteria. A run that stopped without a good-quality
// gait is followed by a new, independent run (a fresh population from the
// next seed), at most K runs a seed, all within the seed's budget. A seed's
// evaluations count every run it made.
//
// --widen K: whenever a new best of good quality (--widen-upright 1: a new
// best that stays up) has its cycle time on a bound (sim::cycle_time_bound_binding), that bound is widened by the documented
// rule (sim::kWidenFactor) and the search starts again from the best (its
// genome is the new optimiser's first individual), at most K times a seed.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/flags/flag_parser.hpp"
#include "common/genome/genome_file.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/model/model_variant.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/gait_quality.hpp"
#include "server/opt/optimizer_factory.hpp"

namespace {

using namespace strider;

struct Options {
  std::string optimiser = "ga";  // the better one on Homo (docs/optimiser.md)
  std::string species = "homo";
  int seed_first = 1, seed_last = 5;
  long long budget = 50000;
  int population = 0;  // 0: the optimiser's default
  double robust = 0;   // start speed factors 1 -+ robust; 0: off
  bool step_robust = false;  // also at half the step (step factors 1, 0.5)
  int widen = 0;       // at most this many cycle-time bound widenings per seed
  bool widen_upright = false;  // widen for a best that stays up, not only for a good-quality one
  double fall_penalty = 0;  // <evaluation fall_penalty_fraction>
  int stall = 0;       // GA stall_generations; 0: never stops early
  int tries = 1;       // independent runs a seed until one is good quality
  bool centre = false; // first genome (CMA-ES: first mean) at the centre of the bounds, not random
  double dt_s = 1e-3;
  int threads = 0;     // 0: hardware concurrency
  std::string models = STRIDER_MODELS_DIR;
  std::string model_file;   // non-empty: this model instead of models/species.xml
  std::string from_genome;  // non-empty: the first genome
  double sigma0 = 0;        // CMA-ES sigma0_fraction; 0: its default
  std::string extra_params;  // --params: more `key = value` params lines, ';'-separated
  std::string out_dir;  // non-empty: each seed's best genome and its model written here
  std::string then;         // non-empty: the optimiser that takes over at then_at evaluations
  long long then_at = 0;
  std::string then_params;  // its params, ';'-separated
};

constexpr const char* kUsage =
    "usage: strider-bench-search [--optimiser ga|cmaes] [--species NAME] "
    "[--seeds A-B] [--budget EVALS] [--population N] [--robust E] [--step-robust 0|1] [--widen K] [--widen-upright 0|1] [--fall-penalty F] [--stall G] [--tries K] [--centre 0|1] [--dt S] [--threads N] "
    "[--models DIR] [--model FILE] [--from GENOME] [--sigma0 F] [--params TEXT] [--out DIR] [--then KIND --then-at EVALS --then-params TEXT]\n";

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "strider-bench-search: %s\n%s", why.c_str(), kUsage);
  std::exit(2);
}

double number(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(d)) usage(flag + " '" + v + "' is not a number");
  return d;
}

Options parse(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const flags::ParsedFlags a = flags::parse_flags(
      args, {{"--optimiser", "--species", "--seeds", "--budget", "--population", "--robust", "--step-robust",
              "--widen", "--widen-upright", "--fall-penalty", "--stall", "--tries", "--centre", "--dt", "--threads",
              "--models", "--model", "--from", "--sigma0", "--out", "--params", "--then", "--then-at",
              "--then-params"},
             {"--help", "-h"},
             {}});
  if (a.has("--help") || a.has("-h")) {
    std::printf("%s", kUsage);
    std::exit(0);
  }
  if (const auto p = a.first_problem()) usage(flags::describe_problem(*p));
  Options o;
  for (const auto& [f, v] : a.values) {
    if (f == "--optimiser") o.optimiser = v;
    else if (f == "--species") o.species = v;
    else if (f == "--seeds") {
      const auto dash = v.find('-');
      o.seed_first = static_cast<int>(number(f, v.substr(0, dash)));
      o.seed_last = dash == std::string::npos ? o.seed_first : static_cast<int>(number(f, v.substr(dash + 1)));
      if (o.seed_first < 0 || o.seed_last < o.seed_first) usage("--seeds '" + v + "' is not a range A-B");
    } else if (f == "--budget") o.budget = static_cast<long long>(number(f, v));
    else if (f == "--population") o.population = static_cast<int>(number(f, v));
    else if (f == "--robust") o.robust = number(f, v);
    else if (f == "--step-robust") o.step_robust = number(f, v) != 0;
    else if (f == "--widen") o.widen = static_cast<int>(number(f, v));
    else if (f == "--widen-upright") o.widen_upright = number(f, v) != 0;
    else if (f == "--fall-penalty") o.fall_penalty = number(f, v);
    else if (f == "--stall") o.stall = static_cast<int>(number(f, v));
    else if (f == "--tries") o.tries = static_cast<int>(number(f, v));
    else if (f == "--centre") o.centre = number(f, v) != 0;
    else if (f == "--dt") o.dt_s = number(f, v);
    else if (f == "--threads") o.threads = static_cast<int>(number(f, v));
    else if (f == "--models") o.models = v;
    else if (f == "--model") o.model_file = v;
    else if (f == "--from") o.from_genome = v;
    else if (f == "--sigma0") o.sigma0 = number(f, v);
    else if (f == "--out") o.out_dir = v;
    else if (f == "--params") o.extra_params = v;
    else if (f == "--then") o.then = v;
    else if (f == "--then-at") o.then_at = static_cast<long long>(number(f, v));
    else if (f == "--then-params") o.then_params = v;
  }
  if (o.budget < 1) usage("--budget must be at least 1");
  if (!(o.robust >= 0 && o.robust <= 0.5)) usage("--robust must be in [0, 0.5]");
  if (!(o.dt_s > 0)) usage("--dt must be > 0");
  if (o.stall < 0) usage("--stall must be >= 0");
  if (o.tries < 1) usage("--tries must be at least 1");
  if (o.centre && !o.from_genome.empty()) usage("--centre and --from both choose the first genome");
  if (o.sigma0 < 0 || (o.sigma0 > 0 && o.optimiser != "cmaes")) usage("--sigma0 is CMA-ES's and must be > 0");
  if (!o.then.empty() && o.then_at < 1) usage("--then needs --then-at EVALS >= 1");
  if (!o.then.empty() && o.tries > 1) usage("--then and --tries cannot be combined");
  if (o.threads <= 0) o.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // Made now, so a folder that cannot be made fails before the search, not after it.
  std::error_code made;
  if (!o.out_dir.empty()) std::filesystem::create_directories(o.out_dir, made);
  if (made) usage("--out: cannot make the folder " + o.out_dir + ": " + made.message());
  return o;
}

// Evaluates genomes[i] into out[i] on `threads` threads.
void evaluate_all(const CompiledModel& model, const std::vector<const std::vector<double>*>& genomes,
                  std::vector<sim::EvaluationResult>& out, int threads) {
  out.assign(genomes.size(), {});
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < genomes.size();) {
      auto r = sim::evaluate(model, *genomes[i]);
      if (r.ok()) {
        out[i] = std::move(r).value();
      } else {
        out[i].fitness = -1e9;  // cannot happen for genomes inside the bounds
        out[i].fell = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

// --params / --then-params text ("a = 1;b = 2") as params lines.
std::string param_lines(const std::string& semicolon_separated) {
  std::string lines;
  for (char c : semicolon_separated) lines += c == ';' ? '\n' : c;
  return lines + "\n";
}

constexpr long long kProgressEvals = 5000;     // a best-so-far line this often
constexpr std::uint64_t kTrySeedStride = 7919;  // try t of seed s runs with seed s + t x this

struct SeedOutcome {
  std::optional<long long> evals_to_good_quality;
  double wall_to_good_quality_s = 0;
  long long evaluations = 0;
  double best_fitness_m = 0;
  sim::EvaluationResult best;
  sim::EvaluationResult half_step;
  bool bound_binding = false;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const auto base = load_model_file(o.model_file.empty() ? o.models + "/" + o.species + ".xml" : o.model_file);
  if (!base.ok()) {
    std::fprintf(stderr, "%s\n", to_string(base.errors()).c_str());
    return 1;
  }
  ModelVariant variant;
  variant.reason = "strider-bench-search";
  variant.dt_s = o.dt_s;
  if (o.robust > 0) variant.start_speed_factors = robust_start_speed_factors(o.robust);
  if (o.step_robust) variant.step_factors = std::vector<double>{1.0, 0.5};
  if (o.fall_penalty > 0) variant.fall_penalty_fraction = o.fall_penalty;
  const auto model = make_model_variant(base.value(), variant);
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", to_string(model.errors()).c_str());
    return 1;
  }
  const std::vector<opt::GeneBound> bounds = genome::GenomeLayout(model.value()).all_bounds();
  std::vector<std::vector<double>> initial;  // --centre: one genome at the middle of every gene's range
  if (o.centre) {
    initial.emplace_back();
    for (const auto& b : bounds) initial.back().push_back(0.5 * (b.lo + b.hi));
  }
  if (!o.from_genome.empty()) {
    auto from = genome::load_genome_file(o.from_genome);
    if (!from.ok()) {
      std::fprintf(stderr, "%s\n", to_string(from.errors()).c_str());
      return 1;
    }
    initial.push_back(std::move(from).value());
  }

  std::printf("optimiser: %s\nspecies: %s\nseeds: %d-%d\nbudget_evals: %lld\npopulation: %d\nrobust: %g\n"
              "step_robust: %d\nfall_penalty: %g\nwiden: %d\nwiden_upright: %d\nstall: %d\ntries: %d\ncentre: %d\ndt_s: %g\nthreads: %d\n",
              o.optimiser.c_str(), o.species.c_str(), o.seed_first, o.seed_last, o.budget, o.population, o.robust,
              o.step_robust ? 1 : 0, o.fall_penalty, o.widen, o.widen_upright ? 1 : 0, o.stall, o.tries, o.centre ? 1 : 0, o.dt_s, o.threads);
  if (!o.model_file.empty()) std::printf("model: %s\n", o.model_file.c_str());
  if (!o.from_genome.empty()) std::printf("from: %s\n", o.from_genome.c_str());
  if (o.sigma0 > 0) std::printf("sigma0: %g\n", o.sigma0);
  if (!o.extra_params.empty()) std::printf("params: %s\n", o.extra_params.c_str());
  if (!o.then.empty())
    std::printf("then: %s at %lld evaluations, params %s\n", o.then.c_str(), o.then_at, o.then_params.c_str());
  std::fflush(stdout);
  const auto t_all = std::chrono::steady_clock::now();
  long long total_evals = 0;
  std::vector<SeedOutcome> outcomes;
  for (int seed = o.seed_first; seed <= o.seed_last; ++seed) {
    std::string params;
    if (o.population > 0) params += "population_size = " + std::to_string(o.population) + "\n";
    params += "max_generations = 100000000\n";
    if (o.optimiser == "ga") params += "stall_generations = " + std::to_string(o.stall) + "\n";
    if (o.sigma0 > 0) params += "sigma0_fraction = " + std::to_string(o.sigma0) + "\n";
    params += param_lines(o.extra_params);
    CompiledModel seed_model = model.value();  // widened bounds apply to this seed only
    auto created = opt::create_optimizer(o.optimiser, params, bounds, static_cast<std::uint64_t>(seed), initial);
    if (!created.ok()) {
      std::fprintf(stderr, "%s\n", to_string(created.errors()).c_str());
      return 1;
    }
    std::unique_ptr<opt::Optimizer> optimiser = std::move(created).value();
    int widenings = 0, tries = 1;
    bool handed_over = o.then.empty();
    std::string kind = o.optimiser;  // --then: o.then once handed over
    long long next_progress = kProgressEvals;
    SeedOutcome out;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<sim::EvaluationResult> results;
    std::optional<sim::EvaluationResult> best;
    std::vector<double> best_genes;
    while (out.evaluations < o.budget) {
      opt::Optimizer& opt = *optimiser;
      const std::vector<int> pending = opt.pending();
      std::vector<const std::vector<double>*> genomes;
      for (int i : pending) genomes.push_back(&opt.ask()[static_cast<std::size_t>(i)].genes);
      evaluate_all(seed_model, genomes, results, o.threads);
      bool improved = false;
      for (std::size_t k = 0; k < pending.size(); ++k) {
        ++out.evaluations;
        if (!opt.tell(pending[k], results[k].fitness).ok()) return 1;
        if (!out.evals_to_good_quality && sim::good_quality(seed_model, results[k])) {
          out.evals_to_good_quality = out.evaluations;
          out.wall_to_good_quality_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        if (!best || results[k].fitness > best->fitness) {
          best = results[k];
          best_genes = *genomes[k];
          improved = true;
        }
        if (out.evaluations == next_progress) {
          next_progress += kProgressEvals;
          std::printf("seed_%d_best_at_%lld: %.4f m (%.3f m/s), %s\n", seed, out.evaluations, best->distance_m,
                      best->speed_m_s, best->fell ? "falls" : "stays up");
          std::fflush(stdout);
        }
      }
      // Only a gait worth reporting (good quality) can show that a bound
      // limits the answer; an early random best on a bound shows nothing.
      const bool counts = o.widen_upright ? !best->fell && !best->diverged : sim::good_quality(seed_model, *best);
      const auto side = improved && counts
                            ? sim::cycle_time_bound_binding(seed_model, best->cycle_time_s)
                            : std::nullopt;
      if (side && widenings < o.widen) {
        auto widened = sim::widen_cycle_time_bound(seed_model, *side, "strider-bench-search --widen");
        if (!widened.ok()) return 1;
        const GenomeBounds& g = widened.value().genome;
        std::printf("seed_%d_widened: %s -> %.4g s at evaluation %lld\n", seed,
                    sim::describe_binding(seed_model, *side).c_str(),
                    *side == sim::BoundSide::kLower ? g.cycle_time_min_s : g.cycle_time_max_s, out.evaluations);
        seed_model = std::move(widened).value();
        auto again = opt::create_optimizer(kind, params, genome::GenomeLayout(seed_model).all_bounds(),
                                           static_cast<std::uint64_t>(seed) + 1000003ull * ++widenings, {best_genes});
        if (!again.ok()) return 1;
        optimiser = std::move(again).value();
        continue;
      }
      if (opt.done() && !out.evals_to_good_quality && tries < o.tries) {
        std::printf("seed_%d_try_%d_stopped: evaluation %lld, best so far %.4f m\n", seed, tries, out.evaluations,
                    best->distance_m);
        std::fflush(stdout);
        auto fresh = opt::create_optimizer(o.optimiser, params, bounds,
                                           static_cast<std::uint64_t>(seed) + kTrySeedStride * tries++, initial);
        if (!fresh.ok()) return 1;
        optimiser = std::move(fresh).value();
        continue;
      }
      if (!handed_over && out.evaluations >= o.then_at) {
        handed_over = true;
        const std::string then_params = param_lines(o.then_params) + "max_generations = 100000000\n";
        auto next = opt::create_optimizer(o.then, then_params, genome::GenomeLayout(seed_model).all_bounds(),
                                          static_cast<std::uint64_t>(seed), {best_genes});
        if (!next.ok()) {
          std::fprintf(stderr, "%s\n", to_string(next.errors()).c_str());
          return 1;
        }
        std::printf("seed_%d_then: %s from the best so far (%.4f m) at evaluation %lld\n", seed, o.then.c_str(),
                    best->distance_m, out.evaluations);
        std::fflush(stdout);
        optimiser = std::move(next).value();
        kind = o.then;  // a later widening goes on with this optimiser
        params = then_params;
        continue;
      }
      if (opt.done() || !opt.advance().ok()) break;
    }
    std::printf("seed_%d_tries: %d\n", seed, tries);
    total_evals += out.evaluations;
    out.best = *best;
    out.best_fitness_m = best->fitness;
    auto hs = sim::resimulate_at_half_step(seed_model, best_genes);
    if (hs.ok()) out.half_step = hs.value();
    out.bound_binding = sim::cycle_time_bound_binding(seed_model, out.best.cycle_time_s).has_value();
    if (!o.out_dir.empty()) {
      const std::string stem = o.out_dir + "/seed-" + std::to_string(seed);
      std::ofstream g(stem + ".genome", std::ios::binary | std::ios::trunc);
      g << genome::format_genome(genome::GenomeLayout(seed_model), best_genes);
      std::ofstream m(stem + ".xml", std::ios::binary | std::ios::trunc);
      m << seed_model.text;
      if (!g || !m) usage("cannot write " + stem + ".genome or " + stem + ".xml");
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("seed_%d_evaluations: %lld\nseed_%d_evals_to_good_quality: %s\n", seed, out.evaluations, seed,
                out.evals_to_good_quality ? std::to_string(*out.evals_to_good_quality).c_str() : "none");
    std::printf("seed_%d_best_distance_m: %.4f\nseed_%d_best_speed_m_s: %.4f\nseed_%d_best_fell: %s\n"
                "seed_%d_best_cycle_time_s: %.4f\nseed_%d_cycle_time_bound_binding: %s\n",
                seed, out.best.distance_m, seed, out.best.speed_m_s, seed, out.best.fell ? "yes" : "no", seed,
                out.best.cycle_time_s, seed, out.bound_binding ? "yes" : "no");
    std::printf("seed_%d_best_energy_guard_ratio: %.4f\nseed_%d_cycle_time_bounds_s: %.4g-%.4g\n", seed,
                out.best.energy_guard_ratio, seed, seed_model.genome.cycle_time_min_s, seed_model.genome.cycle_time_max_s);
    std::printf("seed_%d_half_step_distance_m: %.4f\nseed_%d_half_step_fell: %s\nseed_%d_wall_s: %.1f\n", seed,
                out.half_step.distance_m, seed, out.half_step.fell ? "yes" : "no", seed, wall);
    std::fflush(stdout);
    outcomes.push_back(std::move(out));
  }
  const double wall_all = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  std::vector<double> to_good, speeds, wall_good;
  int survives_half = 0, binding = 0;
  for (const auto& s : outcomes) {
    if (s.evals_to_good_quality) {
      to_good.push_back(static_cast<double>(*s.evals_to_good_quality));
      wall_good.push_back(s.wall_to_good_quality_s);
    }
    speeds.push_back(s.best.speed_m_s);
    if (!s.half_step.fell && !s.best.fell) ++survives_half;
    if (s.bound_binding) ++binding;
  }
  const auto n = outcomes.size();
  std::printf("good_quality_found: %zu of %zu\n", to_good.size(), n);
  if (to_good.empty()) std::printf("evals_to_good_quality_median: none\nwall_s_to_good_quality_median: none\n");
  else std::printf("evals_to_good_quality_median: %.0f\nwall_s_to_good_quality_median: %.1f\n", median(to_good),
                   median(wall_good));
  std::printf("best_speed_m_s_median: %.4f\nbest_speed_m_s_min: %.4f\nbest_speed_m_s_max: %.4f\n", median(speeds),
              *std::min_element(speeds.begin(), speeds.end()), *std::max_element(speeds.begin(), speeds.end()));
  std::printf("survives_half_step: %d of %zu\ncycle_time_bound_binding: %d of %zu\n", survives_half, n, binding, n);
  std::printf("evals_per_s: %.1f\nwall_s: %.1f\n", static_cast<double>(total_evals) / wall_all, wall_all);
  return 0;
}
