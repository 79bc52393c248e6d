#pragma once
// The read the dashboard needs beyond StoreReader's: a run's per-generation
// summary (the progress curve), on the dashboard's own read connection, in
// one read transaction.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "server/store/store_reader.hpp"

namespace strider::server::http {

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
