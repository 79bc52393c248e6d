#pragma once
// Parameters of the generational GA. Stored with every run (runs.ga_params)
// in the text form below, so a run can be audited and resumed with exactly
// the parameters it started with.
//
// Text form: one `key = value` per line, '#' starts a comment, keys in any
// order, missing keys take the defaults below (so parameters stored by an
// older build still parse). Doubles are written in the shortest form that
// reads back to the same bits.
#include <functional>
#include <string>
#include <string_view>

#include "common/core/diagnostic.hpp"
#include "common/core/result.hpp"

namespace strider::opt {

enum class CrossoverKind { uniform, blend };
enum class BoundaryMode { reflect, clamp };

std::string_view to_string(CrossoverKind kind);
std::string_view to_string(BoundaryMode mode);
// Parses "reflect" / "clamp" into field (a params-text setter; CMA-ES too).
std::function<bool(std::string_view)> boundary_param(BoundaryMode& field);

struct GaParams {
  int population_size = 1000;   // individuals per generation, >= 2
  int max_generations = 1000;   // generations evaluated at most (0 .. max-1)
  int elite_count = 2;          // best k copied unchanged (fitness kept), < population
  int tournament_size = 3;      // >= 1; 1 means no selection pressure
  CrossoverKind crossover = CrossoverKind::uniform;
  double crossover_probability = 0.9;  // per pair of parents, [0, 1]
  double blend_alpha = 0.5;            // BLX-alpha extension, >= 0 (blend only)
  double mutation_probability = 0.05;  // per gene, [0, 1]
  double mutation_sigma_fraction = 0.1;  // Gaussian sigma / gene range, > 0
  BoundaryMode boundary = BoundaryMode::reflect;
  // Early stop: done when the best fitness after the latest generation has
  // improved by no more than stall_fraction * |best| over the last
  // stall_generations generations. stall_generations = 0 disables it.
  int stall_generations = 50;
  double stall_fraction = 0.001;

  // Every violated constraint, each naming the key; empty when valid.
  Diagnostics validate(std::string_view source = "ga params") const;
  std::string to_text() const;
  // Parses and validates; diagnostics carry the line number.
  static Result<GaParams> from_text(std::string_view text, std::string_view source = "ga params");

  bool operator==(const GaParams&) const = default;
};

}  // namespace strider::opt
