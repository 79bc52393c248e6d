#include "server/opt/genetic_algorithm.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>

#include "common/core/byte_codec.hpp"
#include "server/opt/ga_operators.hpp"
#include "server/opt/optimizer_state.hpp"

namespace strider::opt {
namespace {

constexpr std::uint32_t kGaVersion = 1;

Diagnostic ga_error(std::string element, std::string message) {
  return Diagnostic{"ga", 0, std::move(element), "", std::move(message)};
}

}  // namespace

GeneticAlgorithm::GeneticAlgorithm(GaParams params, std::vector<GeneBound> bounds, std::uint64_t seed)
    : GenerationalOptimizer(std::move(bounds), seed), params_(std::move(params)) {}

Result<GeneticAlgorithm> GeneticAlgorithm::create(const GaParams& params, std::vector<GeneBound> bounds,
                                                  std::uint64_t seed,
                                                  const std::vector<std::vector<double>>& initial) {
  Diagnostics d = params.validate();
  Diagnostics b = check_bounds(bounds, "ga");
  d.insert(d.end(), b.begin(), b.end());
  for (std::size_t i = 0; i < initial.size() && b.empty(); ++i) {
    if (initial[i].size() != bounds.size())
      d.push_back(ga_error("initial genome " + std::to_string(i), "has " + std::to_string(initial[i].size()) +
                                                                      " genes, expected " + std::to_string(bounds.size())));
    else if (!inside(initial[i], bounds))
      d.push_back(ga_error("initial genome " + std::to_string(i), "has a gene outside its bounds"));
  }
  if (!d.empty()) return d;
  GeneticAlgorithm ga(params, std::move(bounds), seed);
  const auto n = static_cast<std::size_t>(params.population_size);
  ga.population_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Candidate& c = ga.population_[i];
    c.index = static_cast<int>(i);
    if (i < initial.size()) {
      c.genes = initial[i];
    } else {
      c.genes.resize(ga.bounds_.size());
      for (std::size_t g = 0; g < ga.bounds_.size(); ++g) c.genes[g] = ga.rng_.uniform(ga.bounds_[g].lo, ga.bounds_[g].hi);
    }
  }
  return ga;
}

Result<TellOutcome> GeneticAlgorithm::tell(int index, double fitness) {
  auto told = GenerationalOptimizer::tell(index, fitness);
  if (told.ok() && told.value() == TellOutcome::recorded && generation_complete()) best_history_.push_back(tally_.best->fitness);
  return told;
}

bool GeneticAlgorithm::stalled() const {
  const auto n = static_cast<std::size_t>(params_.stall_generations);
  if (n == 0 || best_history_.size() <= n) return false;
  const double now = best_history_.back();
  const double then = best_history_[best_history_.size() - 1 - n];
  return now - then <= params_.stall_fraction * std::abs(then);
}

bool GeneticAlgorithm::done() const {
  return generation_complete() && (generation_ + 1 >= params_.max_generations || stalled());
}

Result<int> GeneticAlgorithm::advance() {
  if (!generation_complete())
    return Result<int>::failure(ga_error("generation " + std::to_string(generation_),
                                         std::to_string(population_.size() - static_cast<std::size_t>(tally_.told)) +
                                             " individuals still have no fitness"));
  if (done()) return Result<int>::failure(ga_error("generation " + std::to_string(generation_), "the run is done"));
  const std::size_t n = population_.size();
  std::vector<double> fitness(n);
  for (std::size_t i = 0; i < n; ++i) fitness[i] = *population_[i].fitness;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fitness[a] > fitness[b]; });

  std::vector<Candidate> next;
  next.reserve(n);
  for (int e = 0; e < params_.elite_count; ++e) {
    const Candidate& src = population_[order[static_cast<std::size_t>(e)]];
    next.push_back(Candidate{e, src.genes, src.fitness});
  }
  while (next.size() < n) {
    std::vector<double> a = population_[tournament_select(fitness, params_.tournament_size, rng_)].genes;
    std::vector<double> b = population_[tournament_select(fitness, params_.tournament_size, rng_)].genes;
    if (rng_.uniform01() < params_.crossover_probability) {
      if (params_.crossover == CrossoverKind::uniform) uniform_crossover(a, b, rng_);
      else blend_crossover(a, b, params_.blend_alpha, bounds_, params_.boundary, rng_);
    }
    gaussian_mutate(a, bounds_, params_.mutation_probability, params_.mutation_sigma_fraction, params_.boundary, rng_);
    gaussian_mutate(b, bounds_, params_.mutation_probability, params_.mutation_sigma_fraction, params_.boundary, rng_);
    next.push_back(Candidate{static_cast<int>(next.size()), std::move(a), std::nullopt});
    if (next.size() < n) next.push_back(Candidate{static_cast<int>(next.size()), std::move(b), std::nullopt});
  }
  population_ = std::move(next);
  ++generation_;
  tally_.told = 0;
  for (const auto& c : population_)
    if (c.fitness) ++tally_.told;  // elites; tally_.best already covers them
  if (generation_complete()) best_history_.push_back(tally_.best->fitness);
  return generation_;
}

// Layout: "STROPT1\0", str "ga", u32 version, str params text, u64 seed,
// u32 genes, genes x (f64 lo, f64 hi), 4 x u64 rng, u8 has_spare, f64 spare,
// u32 generation, u32 population, population x (genes x f64, u8 told,
// f64 fitness), u8 has_best [u32 gen, u32 index, f64 fitness, genes x f64],
// u32 history, history x f64, u64 evaluations. Nothing may follow.
std::vector<std::uint8_t> GeneticAlgorithm::save_state() const {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  write_state_header(w, kind(), kGaVersion, params_.to_text(), seed_, bounds_);
  write_rng(w, rng_);
  w.u32(static_cast<std::uint32_t>(generation_));
  write_population(w, population_);
  write_best(w, tally_.best);
  w.u32(static_cast<std::uint32_t>(best_history_.size()));
  for (double h : best_history_) w.f64(h);
  w.u64(static_cast<std::uint64_t>(tally_.evaluations));
  return out;
}

Result<GeneticAlgorithm> GeneticAlgorithm::restore(std::span<const std::uint8_t> bytes) {
  ByteCursor r(bytes);
  auto fail = [&](const std::string& what) {
    return Result<GeneticAlgorithm>::failure(
        Diagnostic{"ga state", 0, "byte " + std::to_string(r.position()), "", what});
  };
  std::string params_text;
  std::uint64_t seed = 0;
  std::uint32_t n_genes = 0;
  if (auto why = read_state_start(r, "ga", "GA", kGaVersion, params_text, seed, n_genes); !why.empty()) return fail(why);
  Result<GaParams> params = GaParams::from_text(params_text, "ga state params");
  if (!params) return params.errors();
  if (n_genes == 0 || n_genes > 100000) return fail("implausible gene count " + std::to_string(n_genes));
  std::vector<GeneBound> bounds;
  if (auto why = read_bounds(r, n_genes, bounds); !why.empty()) return fail(why);
  if (Diagnostics d = check_bounds(bounds, "ga"); !d.empty()) return d;

  GeneticAlgorithm ga(params.value(), std::move(bounds), seed);
  if (auto why = read_rng(r, ga.rng_); !why.empty()) return fail(why);
  std::uint32_t generation = 0, pop = 0;
  if (!r.u32(generation) || !r.u32(pop)) return fail("truncated before the population");
  if (generation >= static_cast<std::uint32_t>(ga.params_.max_generations))
    return fail("generation " + std::to_string(generation) + " is past max_generations");
  if (pop != static_cast<std::uint32_t>(ga.params_.population_size))
    return fail("population has " + std::to_string(pop) + " individuals, parameters say " +
                std::to_string(ga.params_.population_size));
  ga.generation_ = static_cast<int>(generation);
  if (auto why = read_population(r, pop, ga.bounds_, ga.population_, ga.tally_); !why.empty()) return fail(why);
  if (auto why = read_best(r, generation, pop, ga.bounds_, ga.tally_); !why.empty()) return fail(why);
  std::uint32_t n_hist = 0;
  if (!r.u32(n_hist) || n_hist > generation + 1) return fail("invalid best-fitness history length");
  ga.best_history_.resize(n_hist);
  for (double& h : ga.best_history_)
    if (!r.f64(h)) return fail("truncated in the best-fitness history");
  std::uint64_t evals = 0;
  if (!r.u64(evals)) return fail("truncated at the evaluation count");
  ga.tally_.evaluations = static_cast<std::int64_t>(evals);
  if (r.remaining() != 0) return fail(std::to_string(r.remaining()) + " unexpected bytes after the state");
  if (ga.tally_.told > 0 && !ga.tally_.best) return fail("individuals have fitness but there is no best individual");
  return ga;
}

}  // namespace strider::opt
