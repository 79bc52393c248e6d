#pragma once
// TEMPORARY (replaced by the cmaes branch's factory at merge).
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "common/core/result.hpp"
#include "common/objective/gene_bound.hpp"
#include "server/opt/optimizer.hpp"

namespace strider::opt {
Result<std::unique_ptr<Optimizer>> create_optimizer(std::string_view kind, std::string_view params_text,
                                                    std::vector<GeneBound> bounds, std::uint64_t seed,
                                                    const std::vector<std::vector<double>>& initial = {});
}
