#include "server/opt/differential_evolution.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "common/core/byte_codec.hpp"
#include "server/opt/optimizer_state.hpp"

namespace strider::opt {
namespace {

constexpr std::uint32_t kDeVersion = 1;
// jDE's constants (Brest et al. 2006): probabilities of drawing a new F or
// CR, F's range, and every individual's first F and CR.
constexpr double kTauF = 0.1, kTauCr = 0.1, kFLow = 0.1, kFRange = 0.9, kFirstF = 0.5, kFirstCr = 0.9;

Diagnostic de_error(std::string element, std::string message) {
  return Diagnostic{"de", 0, std::move(element), "", std::move(message)};
}

std::string where(int generation, int index) {
  return "generation " + std::to_string(generation) + " individual " + std::to_string(index);
}

bool valid_controls(double f, double cr) { return f >= kFLow && f <= kFLow + kFRange && cr >= 0.0 && cr <= 1.0; }

}  // namespace

DifferentialEvolution::DifferentialEvolution(DeParams params, std::vector<GeneBound> bounds, std::uint64_t seed)
    : params_(std::move(params)), bounds_(std::move(bounds)), seed_(seed), rng_(seed) {}

Result<DifferentialEvolution> DifferentialEvolution::create(const DeParams& params, std::vector<GeneBound> bounds,
                                                            std::uint64_t seed,
                                                            const std::vector<std::vector<double>>& initial) {
  Diagnostics d = params.validate();
  Diagnostics b = check_bounds(bounds, "de");
  d.insert(d.end(), b.begin(), b.end());
  for (std::size_t i = 0; i < initial.size() && b.empty(); ++i) {
    if (initial[i].size() != bounds.size())
      d.push_back(de_error("initial genome " + std::to_string(i), "has " + std::to_string(initial[i].size()) +
                                                                      " genes, expected " + std::to_string(bounds.size())));
    else if (!inside(initial[i], bounds))
      d.push_back(de_error("initial genome " + std::to_string(i), "has a gene outside its bounds"));
  }
  if (!d.empty()) return d;
  DifferentialEvolution de(params, std::move(bounds), seed);
  const auto n = static_cast<std::size_t>(params.population_size);
  de.trials_.resize(n);
  de.trial_f_.assign(n, kFirstF);
  de.trial_cr_.assign(n, kFirstCr);
  for (std::size_t i = 0; i < n; ++i) {
    Candidate& c = de.trials_[i];
    c.index = static_cast<int>(i);
    if (i < initial.size()) {
      c.genes = initial[i];
    } else {
      c.genes.resize(de.bounds_.size());
      for (std::size_t g = 0; g < de.bounds_.size(); ++g) c.genes[g] = de.rng_.uniform(de.bounds_[g].lo, de.bounds_[g].hi);
    }
  }
  return de;
}

std::vector<int> DifferentialEvolution::pending() const {
  std::vector<int> out;
  for (const auto& c : trials_)
    if (!c.fitness) out.push_back(c.index);
  return out;
}

Result<TellOutcome> DifferentialEvolution::tell(int index, double fitness) {
  if (index < 0 || index >= static_cast<int>(trials_.size()))
    return Result<TellOutcome>::failure(de_error(where(generation_, index), "index out of range (population " +
                                                                               std::to_string(trials_.size()) + ")"));
  if (!std::isfinite(fitness))
    return Result<TellOutcome>::failure(
        de_error(where(generation_, index),
                 "fitness " + exact_number(fitness) + " is not finite; score a failed evaluation with a finite penalty"));
  Candidate& c = trials_[static_cast<std::size_t>(index)];
  if (c.fitness) {
    if (*c.fitness == fitness) return TellOutcome::duplicate;
    return Result<TellOutcome>::failure(de_error(where(generation_, index), "already has fitness " +
                                                                               exact_number(*c.fitness) +
                                                                               "; refusing a different value " +
                                                                               exact_number(fitness)));
  }
  c.fitness = fitness;
  ++evaluations_;
  ++told_;
  if (!best_ || better(fitness, generation_, index, *best_)) best_ = BestIndividual{generation_, index, fitness, c.genes};
  if (generation_complete()) best_history_.push_back(best_->fitness);
  return TellOutcome::recorded;
}

std::optional<GenerationSummary> DifferentialEvolution::summary() const {
  if (!generation_complete()) return std::nullopt;
  GenerationSummary s{generation_, *trials_[0].fitness, 0.0};
  double sum = 0.0;  // in index order: the same bits whatever the tell order
  for (const auto& c : trials_) {
    s.best_fitness = std::max(s.best_fitness, *c.fitness);
    sum += *c.fitness;
  }
  s.mean_fitness = sum / static_cast<double>(trials_.size());
  return s;
}

bool DifferentialEvolution::stalled() const {
  const auto n = static_cast<std::size_t>(params_.stall_generations);
  if (n == 0 || best_history_.size() <= n) return false;
  const double now = best_history_.back();
  const double then = best_history_[best_history_.size() - 1 - n];
  return now - then <= params_.stall_fraction * std::abs(then);
}

bool DifferentialEvolution::done() const {
  return generation_complete() && (generation_ + 1 >= params_.max_generations || stalled());
}

std::vector<double> DifferentialEvolution::mutant(std::size_t i, double f, const std::vector<std::size_t>& by_fitness) {
  const std::uint64_t np = parents_.size();
  auto distinct = [&](std::initializer_list<std::size_t> taken) {
    for (;;) {
      const auto r = static_cast<std::size_t>(rng_.below(np));
      if (std::find(taken.begin(), taken.end(), r) == taken.end()) return r;
    }
  };
  const std::size_t r1 = distinct({i});
  const std::size_t r2 = distinct({i, r1});
  const std::vector<double>& x = parents_[i].genes;
  std::vector<double> v(x.size());
  if (params_.strategy == DeStrategy::rand1) {
    const std::size_t r3 = distinct({i, r1, r2});
    for (std::size_t j = 0; j < v.size(); ++j)
      v[j] = parents_[r1].genes[j] + f * (parents_[r2].genes[j] - parents_[r3].genes[j]);
  } else {
    const auto top = static_cast<std::uint64_t>(
        std::max(1.0, std::ceil(params_.pbest_fraction * static_cast<double>(np))));
    const std::vector<double>& pbest = parents_[by_fitness[rng_.below(top)]].genes;
    for (std::size_t j = 0; j < v.size(); ++j)
      v[j] = x[j] + f * (pbest[j] - x[j]) + f * (parents_[r1].genes[j] - parents_[r2].genes[j]);
  }
  return v;
}

void DifferentialEvolution::breed_trials() {
  const std::size_t np = parents_.size(), n = bounds_.size();
  std::vector<std::size_t> by_fitness(np);  // fitness desc, index asc
  std::iota(by_fitness.begin(), by_fitness.end(), std::size_t{0});
  std::stable_sort(by_fitness.begin(), by_fitness.end(),
                   [&](std::size_t a, std::size_t b) { return parents_[a].fitness > parents_[b].fitness; });
  for (std::size_t i = 0; i < np; ++i) {
    const Member& p = parents_[i];
    double f = p.f, cr = p.cr;
    if (rng_.uniform01() < kTauF) f = kFLow + kFRange * rng_.uniform01();
    if (rng_.uniform01() < kTauCr) cr = rng_.uniform01();
    const std::vector<double> v = mutant(i, f, by_fitness);
    const auto forced = static_cast<std::size_t>(rng_.below(n));
    std::vector<double> u = p.genes;
    for (std::size_t j = 0; j < n; ++j) {
      if (j != forced && !(rng_.uniform01() < cr)) continue;
      const GeneBound b = bounds_[j];
      u[j] = v[j] < b.lo ? 0.5 * (b.lo + p.genes[j]) : v[j] > b.hi ? 0.5 * (b.hi + p.genes[j]) : v[j];
    }
    trials_[i] = Candidate{static_cast<int>(i), std::move(u), std::nullopt};
    trial_f_[i] = f;
    trial_cr_[i] = cr;
  }
}

Result<int> DifferentialEvolution::advance() {
  if (!generation_complete())
    return Result<int>::failure(de_error("generation " + std::to_string(generation_),
                                         std::to_string(trials_.size() - static_cast<std::size_t>(told_)) +
                                             " individuals still have no fitness"));
  if (done()) return Result<int>::failure(de_error("generation " + std::to_string(generation_), "the run is done"));
  if (parents_.empty()) parents_.resize(trials_.size());
  const bool first = generation_ == 0;
  for (std::size_t i = 0; i < trials_.size(); ++i) {
    const double fit = *trials_[i].fitness;
    if (first || fit >= parents_[i].fitness) parents_[i] = Member{trials_[i].genes, fit, trial_f_[i], trial_cr_[i]};
  }
  breed_trials();
  ++generation_;
  told_ = 0;
  return generation_;
}

// Layout: "STROPT1\0", str "de", u32 version, str params text, u64 seed,
// u32 genes, genes x (f64 lo, f64 hi), 4 x u64 rng, u8 has_spare, f64 spare,
// u32 generation, u32 trials, trials x (genes x f64, u8 told, f64 fitness),
// trials x (f64 F, f64 CR), u32 parents (0 in generation 0, else NP),
// parents x (genes x f64, f64 fitness, f64 F, f64 CR), u8 has_best [u32 gen,
// u32 index, f64 fitness, genes x f64], u32 history, history x f64,
// u64 evaluations. Nothing may follow.
std::vector<std::uint8_t> DifferentialEvolution::save_state() const {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  write_state_header(w, kind(), kDeVersion, params_.to_text(), seed_, bounds_);
  write_rng(w, rng_);
  w.u32(static_cast<std::uint32_t>(generation_));
  write_population(w, trials_);
  for (std::size_t i = 0; i < trials_.size(); ++i) {
    w.f64(trial_f_[i]);
    w.f64(trial_cr_[i]);
  }
  w.u32(static_cast<std::uint32_t>(parents_.size()));
  for (const Member& m : parents_) {
    for (double g : m.genes) w.f64(g);
    w.f64(m.fitness);
    w.f64(m.f);
    w.f64(m.cr);
  }
  write_best(w, best_);
  w.u32(static_cast<std::uint32_t>(best_history_.size()));
  for (double h : best_history_) w.f64(h);
  w.u64(static_cast<std::uint64_t>(evaluations_));
  return out;
}

Result<DifferentialEvolution> DifferentialEvolution::restore(std::span<const std::uint8_t> bytes) {
  ByteCursor r(bytes);
  auto fail = [&](const std::string& what) {
    return Result<DifferentialEvolution>::failure(
        Diagnostic{"de state", 0, "byte " + std::to_string(r.position()), "", what});
  };
  std::string magic, tag, params_text;
  std::uint8_t nul = 1;
  if (!r.raw(kStateMagic.size(), magic) || magic != kStateMagic || !r.u8(nul) || nul != 0)
    return fail("not a saved optimiser state (bad magic)");
  if (!r.str(tag, 16) || tag != "de") return fail("optimiser type is '" + tag + "', expected 'de'");
  std::uint32_t version = 0;
  if (!r.u32(version) || version != kDeVersion) return fail("unsupported DE state version " + std::to_string(version));
  if (!r.str(params_text, 1 << 16)) return fail("truncated in the parameters");
  Result<DeParams> params = DeParams::from_text(params_text, "de state params");
  if (!params) return params.errors();
  std::uint64_t seed = 0;
  std::uint32_t n_genes = 0;
  if (!r.u64(seed) || !r.u32(n_genes)) return fail("truncated in the header");
  if (n_genes == 0 || n_genes > 100000) return fail("implausible gene count " + std::to_string(n_genes));
  std::vector<GeneBound> bounds(n_genes);
  for (auto& b : bounds)
    if (!r.f64(b.lo) || !r.f64(b.hi)) return fail("truncated in the bounds");
  if (Diagnostics d = check_bounds(bounds, "de"); !d.empty()) return d;

  DifferentialEvolution de(params.value(), std::move(bounds), seed);
  Rng::State s{};
  for (auto& word : s)
    if (!r.u64(word)) return fail("truncated in the random state");
  std::uint8_t has_spare = 0;
  double spare = 0.0;
  if (!r.u8(has_spare) || !r.f64(spare)) return fail("truncated in the random state");
  de.rng_ = Rng::from_state(s);
  de.rng_.set_spare_normal(has_spare != 0, spare);

  std::uint32_t generation = 0, np = 0;
  if (!r.u32(generation) || !r.u32(np)) return fail("truncated before the trials");
  if (generation >= static_cast<std::uint32_t>(de.params_.max_generations))
    return fail("generation " + std::to_string(generation) + " is past max_generations");
  if (np != static_cast<std::uint32_t>(de.params_.population_size))
    return fail("the generation has " + std::to_string(np) + " trials, parameters say " +
                std::to_string(de.params_.population_size));
  de.generation_ = static_cast<int>(generation);
  de.trials_.resize(np);
  for (std::uint32_t i = 0; i < np; ++i) {
    Candidate& c = de.trials_[i];
    c.index = static_cast<int>(i);
    c.genes.resize(n_genes);
    for (double& g : c.genes)
      if (!r.f64(g)) return fail("truncated in trial " + std::to_string(i));
    std::uint8_t told = 0;
    double f = 0.0;
    if (!r.u8(told) || !r.f64(f)) return fail("truncated in trial " + std::to_string(i));
    if (!inside(c.genes, de.bounds_)) return fail("trial " + std::to_string(i) + " has a gene outside its bounds");
    if (told) {
      if (!std::isfinite(f)) return fail("trial " + std::to_string(i) + " has a non-finite fitness");
      c.fitness = f;
      ++de.told_;
    }
  }
  de.trial_f_.resize(np);
  de.trial_cr_.resize(np);
  for (std::uint32_t i = 0; i < np; ++i) {
    if (!r.f64(de.trial_f_[i]) || !r.f64(de.trial_cr_[i])) return fail("truncated in trial controls");
    if (!valid_controls(de.trial_f_[i], de.trial_cr_[i]))
      return fail("trial " + std::to_string(i) + " has F or CR outside jDE's ranges");
  }
  std::uint32_t n_parents = 0;
  if (!r.u32(n_parents)) return fail("truncated before the parents");
  if (n_parents != (generation == 0 ? 0 : np))
    return fail(std::to_string(n_parents) + " parents in generation " + std::to_string(generation) + ", expected " +
                std::to_string(generation == 0 ? 0 : np));
  de.parents_.resize(n_parents);
  for (std::uint32_t i = 0; i < n_parents; ++i) {
    Member& m = de.parents_[i];
    m.genes.resize(n_genes);
    for (double& g : m.genes)
      if (!r.f64(g)) return fail("truncated in parent " + std::to_string(i));
    if (!r.f64(m.fitness) || !r.f64(m.f) || !r.f64(m.cr)) return fail("truncated in parent " + std::to_string(i));
    if (!inside(m.genes, de.bounds_) || !std::isfinite(m.fitness) || !valid_controls(m.f, m.cr))
      return fail("parent " + std::to_string(i) + " is invalid (genes, fitness or controls)");
  }
  std::uint8_t has_best = 0;
  if (!r.u8(has_best)) return fail("truncated before the best individual");
  if (has_best) {
    BestIndividual b;
    std::uint32_t bg = 0, bi = 0;
    if (!r.u32(bg) || !r.u32(bi) || !r.f64(b.fitness)) return fail("truncated in the best individual");
    b.generation = static_cast<int>(bg);
    b.index = static_cast<int>(bi);
    b.genes.resize(n_genes);
    for (double& g : b.genes)
      if (!r.f64(g)) return fail("truncated in the best individual");
    if (!std::isfinite(b.fitness) || !inside(b.genes, de.bounds_)) return fail("the best individual is invalid");
    de.best_ = std::move(b);
  }
  std::uint32_t n_hist = 0;
  if (!r.u32(n_hist) || n_hist > generation + 1) return fail("invalid best-fitness history length");
  de.best_history_.resize(n_hist);
  for (double& h : de.best_history_)
    if (!r.f64(h)) return fail("truncated in the best-fitness history");
  std::uint64_t evals = 0;
  if (!r.u64(evals)) return fail("truncated at the evaluation count");
  de.evaluations_ = static_cast<std::int64_t>(evals);
  if (r.remaining() != 0) return fail(std::to_string(r.remaining()) + " unexpected bytes after the state");
  if ((de.told_ > 0 || n_parents > 0) && !de.best_) return fail("individuals have fitness but there is no best individual");
  return de;
}

}  // namespace strider::opt
