#pragma once
// What the store tests start from: a new database of their own, and the
// parameters and RunInfo of the small GA runs they create in it.
#include <cstdint>
#include <memory>
#include <string>

#include "server/opt/ga_params.hpp"
#include "server/store/store.hpp"
#include "server/store/store_types.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::store::testing {

// A new database `file` in a directory of its own, open as `store`.
struct StoreInTempDir {
  explicit StoreInTempDir(const std::string& file)
      : path(dir.file(file)), store(std::move(Store::open(path)).value()) {}
  TempDir dir;
  std::string path;
  std::unique_ptr<Store> store;
};

// No stall stop, so every generation up to the last runs.
inline opt::GaParams small_ga_params(int population_size, int max_generations, int elite_count = 1) {
  opt::GaParams p;
  p.population_size = population_size;
  p.max_generations = max_generations;
  p.elite_count = elite_count;
  p.stall_generations = 0;
  return p;
}

// A run of a synthetic objective (sphere unless told) with `params`.
inline RunInfo objective_run(const std::string& name, std::uint64_t seed, const opt::GaParams& params,
                             const std::string& objective = "sphere") {
  RunInfo info;
  info.name = name;
  info.objective = objective;
  info.seed = seed;
  info.ga_params = params.to_text();
  return info;
}

}  // namespace strider::store::testing
