#include "server/store/genome_blob.hpp"

#include <cmath>
#include <string>

#include "common/core/byte_codec.hpp"

namespace strider::store {

std::vector<std::uint8_t> encode_genome(std::span<const double> genes) {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  for (double g : genes) w.f64(g);
  return out;
}

Result<std::vector<double>> decode_genome(std::span<const std::uint8_t> blob, std::string_view where) {
  if (blob.size() % 8 != 0)
    return Result<std::vector<double>>::failure(
        Diagnostic{"database", 0, std::string(where), "genome", "blob of " + std::to_string(blob.size()) +
                                                                  " bytes is not a whole number of f64 genes"});
  std::vector<double> genes(blob.size() / 8);
  ByteCursor r(blob);
  for (std::size_t i = 0; i < genes.size(); ++i) {
    r.f64(genes[i]);  // the size check above: every read has its 8 bytes
    if (!std::isfinite(genes[i]))
      return Result<std::vector<double>>::failure(
          Diagnostic{"database", 0, std::string(where), "genome", "gene " + std::to_string(i) + " is not finite"});
  }
  return genes;
}

}  // namespace strider::store
