#include "server/opt/optimizer_factory.hpp"

#include <array>
#include <string>

#include "server/opt/cmaes.hpp"
#include "server/opt/genetic_algorithm.hpp"

namespace strider::opt {
namespace {

constexpr std::array<std::string_view, 2> kKinds = {"ga", "cmaes"};

template <class Params, class Opt>
Result<std::unique_ptr<Optimizer>> build(std::string_view params_text, const char* source,
                                         std::vector<GeneBound> bounds, std::uint64_t seed,
                                         const std::vector<std::vector<double>>& initial) {
  Result<Params> params = Params::from_text(params_text, source);
  if (!params) return params.errors();
  Result<Opt> o = Opt::create(params.value(), std::move(bounds), seed, initial);
  if (!o) return o.errors();
  return std::unique_ptr<Optimizer>(std::make_unique<Opt>(std::move(o).value()));
}

}  // namespace

std::span<const std::string_view> optimizer_kinds() { return kKinds; }

Result<std::unique_ptr<Optimizer>> create_optimizer(std::string_view kind, std::string_view params_text,
                                                    std::vector<GeneBound> bounds, std::uint64_t seed,
                                                    const std::vector<std::vector<double>>& initial) {
  if (kind == "ga") return build<GaParams, GeneticAlgorithm>(params_text, "ga params", std::move(bounds), seed, initial);
  if (kind == "cmaes") return build<CmaesParams, Cmaes>(params_text, "cmaes params", std::move(bounds), seed, initial);
  return Result<std::unique_ptr<Optimizer>>::failure(
      Diagnostic{"optimiser", 0, "", "", "unknown optimiser '" + std::string(kind) + "' (known: ga, cmaes)"});
}

}  // namespace strider::opt
