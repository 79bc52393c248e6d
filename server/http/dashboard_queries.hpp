#pragma once
// The reads the dashboard needs beyond StoreReader's: every run in one
// query, and a run's per-generation summary (the progress curve). Both on
// the dashboard's own read connection, each in one read transaction.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "server/store/store_reader.hpp"

namespace strider::server::http {

struct RunRow {
  std::int64_t id = 0;
  std::string name;
  std::string species;  // the model's name, or the objective's
  std::optional<std::string> model_hash;
  store::RunState state = store::RunState::pending;
  std::string optimiser_kind;
  int max_generations = 0;  // from the optimiser's parameters
  int generation = 0;
  std::int64_t evaluations = 0;
  std::optional<double> best_fitness;
  std::optional<std::int64_t> parent_run;
  std::int64_t created_ms = 0;
  std::int64_t updated_ms = 0;
};

// Every run, in id order.
Result<std::vector<RunRow>> list_runs(store::StoreReader& reader);

struct GenerationPoint {
  int generation = 0;
  std::optional<double> best_fitness;
  std::optional<double> mean_fitness;
  std::int64_t completed_ms = 0;
};

// The completed generations of a run in order; at most `max_points`,
// evenly thinned (the first and last always kept) for a long run.
Result<std::vector<GenerationPoint>> generation_history(store::StoreReader& reader, std::int64_t run,
                                                        std::size_t max_points);

}  // namespace strider::server::http
