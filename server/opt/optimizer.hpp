#pragma once
// Ask/tell interface of a generation-based optimiser. The server asks for the
// current generation, hands its genomes to clients in any order, tells each
// fitness as it arrives, and advances once the generation is complete. The
// optimiser never sees clients, leases or the database: "evaluate these N
// genomes somewhere" is the scheduler's job.
//
// Contract every implementation keeps (tests/opt check it for the GA):
// - the next generation depends only on the seed and the fitness of each
//   individual index, never on the order the values arrived in;
// - save_state() at any moment followed by restore() continues bit for bit;
// - fitness must be finite: a failed simulation (a fall) is scored with a
//   finite penalty by the evaluator, NaN/inf are rejected with a diagnostic.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "common/core/result.hpp"

namespace strider::opt {

struct Candidate {
  int index = 0;                  // 0 .. population_size - 1 within the generation
  std::vector<double> genes;      // gene units, inside the optimiser's bounds
  std::optional<double> fitness;  // set once told (elites arrive already known)
};

struct BestIndividual {
  int generation = 0;
  int index = 0;
  double fitness = 0.0;
  std::vector<double> genes;
};

struct GenerationSummary {
  int generation = 0;
  double best_fitness = 0.0;
  double mean_fitness = 0.0;
};

enum class TellOutcome { recorded, duplicate };

class Optimizer {
 public:
  virtual ~Optimizer() = default;

  // Short type tag stored with saved state, e.g. "ga".
  virtual std::string_view kind() const = 0;
  // Index of the current generation, from 0.
  virtual int generation() const = 0;
  // The whole current generation; entries with fitness set need no evaluation.
  virtual const std::vector<Candidate>& ask() const = 0;
  // Indices of the current generation still waiting for a fitness, ascending.
  virtual std::vector<int> pending() const = 0;
  // Records the fitness of one individual of the current generation. The
  // same value twice is a harmless duplicate (a re-issued lease); a different
  // value, an unknown index or a non-finite value is an error.
  virtual Result<TellOutcome> tell(int index, double fitness) = 0;
  virtual bool generation_complete() const = 0;
  // Best and mean of the current generation; only once it is complete.
  virtual std::optional<GenerationSummary> summary() const = 0;
  // Breeds the next generation. Precondition: generation_complete() && !done();
  // otherwise returns a diagnostic and changes nothing. Returns the new index.
  virtual Result<int> advance() = 0;
  // Best individual told so far over the whole run (ties: earliest generation,
  // then lowest index), or nothing before the first tell.
  virtual std::optional<BestIndividual> best() const = 0;
  // Generation complete and a stopping criterion reached.
  virtual bool done() const = 0;
  // Fitness values told so far (duplicates and carried elites not counted).
  virtual std::int64_t evaluations() const = 0;
  // Exact, self-contained state (type tag first).
  virtual std::vector<std::uint8_t> save_state() const = 0;

  // Restores any known optimiser from save_state() bytes, dispatching on the
  // type tag. Bytes come from the database, so every field is validated.
  static Result<std::unique_ptr<Optimizer>> restore(std::span<const std::uint8_t> bytes);
};

}  // namespace strider::opt
