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

}  // namespace strider::opt
