#include "server/store/genome_blob.hpp"

#include <bit>
#include <cmath>
#include <string>

namespace strider::store {

std::vector<std::uint8_t> encode_genome(std::span<const double> genes) {
  std::vector<std::uint8_t> out(genes.size() * 8);
  for (std::size_t i = 0; i < genes.size(); ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(genes[i]);
    for (int b = 0; b < 8; ++b) out[i * 8 + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(bits >> (8 * b));
  }
  return out;
}

Result<std::vector<double>> decode_genome(std::span<const std::uint8_t> blob, std::string_view where) {
  if (blob.size() % 8 != 0)
    return Result<std::vector<double>>::failure(
        Diagnostic{"database", 0, std::string(where), "genome", "blob of " + std::to_string(blob.size()) +
                                                                  " bytes is not a whole number of f64 genes"});
  std::vector<double> genes(blob.size() / 8);
  for (std::size_t i = 0; i < genes.size(); ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b) bits |= static_cast<std::uint64_t>(blob[i * 8 + static_cast<std::size_t>(b)]) << (8 * b);
    genes[i] = std::bit_cast<double>(bits);
    if (!std::isfinite(genes[i]))
      return Result<std::vector<double>>::failure(
          Diagnostic{"database", 0, std::string(where), "genome", "gene " + std::to_string(i) + " is not finite"});
  }
  return genes;
}

}  // namespace strider::store
