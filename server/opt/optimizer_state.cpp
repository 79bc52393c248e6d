#include "server/opt/optimizer_state.hpp"

#include <algorithm>
#include <cmath>

namespace strider::opt {

bool better(double fitness, int generation, int index, const BestIndividual& best) {
  if (fitness != best.fitness) return fitness > best.fitness;
  if (generation != best.generation) return generation < best.generation;
  return index < best.index;
}

Result<TellOutcome> tell_candidate(std::string_view source, int generation, int index, double fitness,
                                   std::vector<Candidate>& population, GenerationTally& tally) {
  auto error = [&](std::string message) {
    return Result<TellOutcome>::failure(Diagnostic{std::string(source), 0,
                                                   "generation " + std::to_string(generation) + " individual " +
                                                       std::to_string(index),
                                                   "", std::move(message)});
  };
  if (index < 0 || index >= static_cast<int>(population.size()))
    return error("index out of range (population " + std::to_string(population.size()) + ")");
  if (!std::isfinite(fitness))
    return error("fitness " + exact_number(fitness) + " is not finite; score a failed evaluation with a finite penalty");
  Candidate& c = population[static_cast<std::size_t>(index)];
  if (c.fitness) {
    if (*c.fitness == fitness) return TellOutcome::duplicate;
    return error("already has fitness " + exact_number(*c.fitness) + "; refusing a different value " +
                 exact_number(fitness));
  }
  c.fitness = fitness;
  ++tally.evaluations;
  ++tally.told;
  if (!tally.best || better(fitness, generation, index, *tally.best))
    tally.best = BestIndividual{generation, index, fitness, c.genes};
  return TellOutcome::recorded;
}

std::vector<int> pending_indices(const std::vector<Candidate>& population) {
  std::vector<int> out;
  for (const auto& c : population)
    if (!c.fitness) out.push_back(c.index);
  return out;
}

GenerationSummary summarise(int generation, const std::vector<Candidate>& population) {
  GenerationSummary s{generation, population[0].fitness.value(), 0.0};
  double sum = 0.0;
  for (const auto& c : population) {
    s.best_fitness = std::max(s.best_fitness, *c.fitness);
    sum += *c.fitness;
  }
  s.mean_fitness = sum / static_cast<double>(population.size());
  return s;
}

Diagnostics check_bounds(const std::vector<GeneBound>& bounds, std::string_view source, std::size_t max_genes) {
  auto error = [&](std::string element, std::string message) {
    return Diagnostic{std::string(source), 0, std::move(element), "", std::move(message)};
  };
  Diagnostics d;
  if (bounds.empty()) d.push_back(error("bounds", "at least one gene is needed"));
  if (bounds.size() > max_genes)
    d.push_back(error("bounds", std::to_string(bounds.size()) + " genes; at most " + std::to_string(max_genes)));
  for (std::size_t i = 0; i < bounds.size(); ++i)
    if (!(std::isfinite(bounds[i].lo) && std::isfinite(bounds[i].hi) && bounds[i].lo < bounds[i].hi))
      d.push_back(error("gene " + std::to_string(i), "bounds must be finite with lo < hi, got [" +
                                                         exact_number(bounds[i].lo) + ", " +
                                                         exact_number(bounds[i].hi) + "]"));
  return d;
}

bool inside(const std::vector<double>& genes, const std::vector<GeneBound>& bounds) {
  if (genes.size() != bounds.size()) return false;
  for (std::size_t i = 0; i < genes.size(); ++i)
    if (!(genes[i] >= bounds[i].lo && genes[i] <= bounds[i].hi)) return false;  // also rejects NaN
  return true;
}

void write_state_header(ByteWriter& w, std::string_view kind, std::uint32_t version, const std::string& params_text,
                        std::uint64_t seed, const std::vector<GeneBound>& bounds) {
  w.raw(kStateMagic);
  w.u8(0);
  w.string(kind);
  w.u32(version);
  w.string(params_text);
  w.u64(seed);
  w.u32(static_cast<std::uint32_t>(bounds.size()));
  for (const auto& b : bounds) {
    w.f64(b.lo);
    w.f64(b.hi);
  }
}

void write_rng(ByteWriter& w, const Rng& rng) {
  for (std::uint64_t word : rng.state()) w.u64(word);
  w.u8(rng.has_spare_normal() ? 1 : 0);
  w.f64(rng.spare_normal());
}

void write_population(ByteWriter& w, const std::vector<Candidate>& population) {
  w.u32(static_cast<std::uint32_t>(population.size()));
  for (const auto& c : population) {
    for (double g : c.genes) w.f64(g);
    w.u8(c.fitness ? 1 : 0);
    w.f64(c.fitness.value_or(0.0));
  }
}

void write_best(ByteWriter& w, const std::optional<BestIndividual>& best) {
  w.u8(best ? 1 : 0);
  if (!best) return;
  w.u32(static_cast<std::uint32_t>(best->generation));
  w.u32(static_cast<std::uint32_t>(best->index));
  w.f64(best->fitness);
  for (double g : best->genes) w.f64(g);
}

std::string read_state_start(ByteCursor& r, std::string_view kind, std::string_view label, std::uint32_t version,
                             std::string& params_text, std::uint64_t& seed, std::uint32_t& genes) {
  std::string magic, tag;
  std::uint8_t nul = 1;
  if (!r.raw(kStateMagic.size(), magic) || magic != kStateMagic || !r.u8(nul) || nul != 0)
    return "not a saved optimiser state (bad magic)";
  if (!r.str(tag, 16) || tag != kind) return "optimiser type is '" + tag + "', expected '" + std::string(kind) + "'";
  std::uint32_t v = 0;
  if (!r.u32(v) || v != version) return "unsupported " + std::string(label) + " state version " + std::to_string(v);
  if (!r.str(params_text, 1 << 16)) return "truncated in the parameters";
  if (!r.u64(seed) || !r.u32(genes)) return "truncated in the header";
  return "";
}

std::string read_bounds(ByteCursor& r, std::uint32_t genes, std::vector<GeneBound>& bounds) {
  bounds.resize(genes);
  for (auto& b : bounds)
    if (!r.f64(b.lo) || !r.f64(b.hi)) return "truncated in the bounds";
  return "";
}

std::string read_rng(ByteCursor& r, Rng& rng) {
  Rng::State s{};
  for (auto& word : s)
    if (!r.u64(word)) return "truncated in the random state";
  std::uint8_t has_spare = 0;
  double spare = 0.0;
  if (!r.u8(has_spare) || !r.f64(spare)) return "truncated in the random state";
  if (has_spare > 1 || !std::isfinite(spare)) return "invalid cached normal deviate";
  rng = Rng::from_state(s);
  rng.set_spare_normal(has_spare != 0, spare);
  return "";
}

std::string read_population(ByteCursor& r, std::uint32_t count, const std::vector<GeneBound>& bounds,
                            std::vector<Candidate>& population, GenerationTally& tally) {
  const std::size_t n = bounds.size();
  if (r.remaining() / (8 * n + 9) < count) return "truncated: too short for " + std::to_string(count) + " individuals";
  population.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    Candidate& c = population[i];
    c.index = static_cast<int>(i);
    c.genes.resize(n);
    for (double& g : c.genes)
      if (!r.f64(g)) return "truncated in individual " + std::to_string(i);
    std::uint8_t told = 0;
    double f = 0.0;
    if (!r.u8(told) || !r.f64(f)) return "truncated in individual " + std::to_string(i);
    if (!inside(c.genes, bounds)) return "individual " + std::to_string(i) + " has a gene outside its bounds";
    if (told > 1) return "individual " + std::to_string(i) + " has an invalid told flag";
    if (told) {
      if (!std::isfinite(f)) return "individual " + std::to_string(i) + " has a non-finite fitness";
      c.fitness = f;
      ++tally.told;
    }
  }
  return "";
}

std::string read_best(ByteCursor& r, std::uint32_t generation, std::uint32_t index_limit,
                      const std::vector<GeneBound>& bounds, GenerationTally& tally) {
  std::uint8_t has_best = 0;
  if (!r.u8(has_best) || has_best > 1) return "truncated or invalid before the best individual";
  if (!has_best) return "";
  BestIndividual b;
  std::uint32_t bg = 0, bi = 0;
  if (!r.u32(bg) || !r.u32(bi) || !r.f64(b.fitness)) return "truncated in the best individual";
  if (bg > generation || bi >= index_limit) return "the best individual's generation or index is out of range";
  b.generation = static_cast<int>(bg);
  b.index = static_cast<int>(bi);
  b.genes.resize(bounds.size());
  for (double& g : b.genes)
    if (!r.f64(g)) return "truncated in the best individual";
  if (!std::isfinite(b.fitness) || !inside(b.genes, bounds)) return "the best individual is invalid";
  tally.best = std::move(b);
  return "";
}

}  // namespace strider::opt
