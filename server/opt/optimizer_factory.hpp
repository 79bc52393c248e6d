#pragma once
// One entry point that builds any optimiser from its kind and its params'
// text form, as a run stores them (runs.optimiser_kind, runs.ga_params): the
// CLI, the benchmark and tests create optimisers without naming each class.
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "common/core/result.hpp"
#include "common/objective/gene_bound.hpp"
#include "server/opt/optimizer.hpp"

namespace strider::opt {

// The kinds create_optimizer knows: "ga" (GeneticAlgorithm, GaParams) and
// "cmaes" (Cmaes, CmaesParams).
std::span<const std::string_view> optimizer_kinds();

// kind "ga" or "cmaes"; params_text the params' to_text() (empty or missing
// keys = defaults). An unknown kind, bad text, bad bounds or bad initial
// genomes give diagnostics.
Result<std::unique_ptr<Optimizer>> create_optimizer(std::string_view kind, std::string_view params_text,
                                                    std::vector<GeneBound> bounds, std::uint64_t seed,
                                                    const std::vector<std::vector<double>>& initial = {});

}  // namespace strider::opt
