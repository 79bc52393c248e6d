#include "server/opt/optimizer.hpp"

#include <string>

#include "server/opt/cmaes.hpp"
#include "server/opt/genetic_algorithm.hpp"

namespace strider::opt {

Result<std::unique_ptr<Optimizer>> Optimizer::restore(std::span<const std::uint8_t> bytes) {
  // Header: 7-byte magic + NUL, then the length-prefixed type tag.
  std::string tag;
  if (bytes.size() >= 12) {
    const std::size_t n = bytes[8] | (bytes[9] << 8) | (bytes[10] << 16) | (static_cast<std::size_t>(bytes[11]) << 24);
    if (n <= 16 && bytes.size() >= 12 + n) tag.assign(reinterpret_cast<const char*>(bytes.data() + 12), n);
  }
  if (tag == "ga") {
    Result<GeneticAlgorithm> ga = GeneticAlgorithm::restore(bytes);
    if (!ga) return ga.errors();
    return std::unique_ptr<Optimizer>(std::make_unique<GeneticAlgorithm>(std::move(ga).value()));
  }
  if (tag == "cmaes") {
    Result<Cmaes> es = Cmaes::restore(bytes);
    if (!es) return es.errors();
    return std::unique_ptr<Optimizer>(std::make_unique<Cmaes>(std::move(es).value()));
  }
  return Result<std::unique_ptr<Optimizer>>::failure(
      Diagnostic{"optimiser state", 0, "", "", "unknown optimiser type '" + tag + "'"});
}

}  // namespace strider::opt
