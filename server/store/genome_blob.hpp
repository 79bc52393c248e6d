#pragma once
// Genome <-> BLOB: genes as IEEE-754 doubles, little-endian, 8 bytes each,
// whatever the host byte order (the database file can move between hosts).
#include <cstdint>
#include <span>
#include <vector>

#include "common/core/result.hpp"

namespace strider::store {

std::vector<std::uint8_t> encode_genome(std::span<const double> genes);
// Fails when the size is not a multiple of 8 or a gene is not finite.
Result<std::vector<double>> decode_genome(std::span<const std::uint8_t> blob, std::string_view where);

}  // namespace strider::store
