#include "server/opt/optimizer_factory.hpp"

#include <string>

#include "server/opt/genetic_algorithm.hpp"

namespace strider::opt {
Result<std::unique_ptr<Optimizer>> create_optimizer(std::string_view kind, std::string_view params_text,
                                                    std::vector<GeneBound> bounds, std::uint64_t seed,
                                                    const std::vector<std::vector<double>>& initial) {
  if (kind != "ga")
    return Result<std::unique_ptr<Optimizer>>::failure(
        Diagnostic{"optimiser", 0, "", "", "unknown optimiser '" + std::string(kind) + "'"});
  auto p = GaParams::from_text(params_text);
  if (!p) return p.errors();
  auto ga = GeneticAlgorithm::create(p.value(), std::move(bounds), seed, initial);
  if (!ga) return ga.errors();
  return std::unique_ptr<Optimizer>(std::make_unique<GeneticAlgorithm>(std::move(ga).value()));
}
}  // namespace strider::opt
