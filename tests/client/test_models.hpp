#pragma once
// Model texts for client tests: the test biped with a 0.3 s time limit (so
// a simulation takes milliseconds) and random genomes inside its bounds.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/core/rng.hpp"
#include "common/core/sha256.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/objective/synthetic_objective.hpp"

namespace strider::client::testing {

inline std::string short_biped_text() {
  std::ifstream in(STRIDER_MODELS_DIR "/test-biped.xml", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string from = "time_limit_s=\"3\"";
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), "time_limit_s=\"0.3\"");
  return text;
}

inline const CompiledModel& short_biped() {
  static const CompiledModel m = load_model_text(short_biped_text(), "short biped").value();
  return m;
}

inline std::vector<double> random_genome(const std::vector<opt::GeneBound>& bounds, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> g;
  for (const auto& b : bounds) g.push_back(rng.uniform(b.lo, b.hi));
  return g;
}

inline std::vector<double> random_biped_genome(std::uint64_t seed) {
  return random_genome(genome::GenomeLayout(short_biped()).all_bounds(), seed);
}

inline std::vector<double> random_synthetic_genome(std::uint64_t seed) {
  return random_genome(opt::synthetic_genome_bounds(), seed);
}

}  // namespace strider::client::testing
