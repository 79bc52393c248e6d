#pragma once
// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the checksum of a
// frame body. Chosen over CRC-32 (zlib) for its better error detection on
// the message sizes we send; implemented here, table-driven (slicing-by-8),
// so the wire format depends on no library's choice of variant.
#include <cstdint>
#include <span>

namespace strider::protocol {

// CRC-32C of `bytes` (initial value 0xFFFFFFFF, final xor 0xFFFFFFFF).
// crc32c("123456789") == 0xE3069283.
std::uint32_t crc32c(std::span<const std::uint8_t> bytes);

// Continues a checksum: crc32c_extend(crc32c(a), b) == crc32c(a || b).
// crc32c_extend(0, a) == crc32c(a), so a running checksum may start at 0.
std::uint32_t crc32c_extend(std::uint32_t crc, std::span<const std::uint8_t> bytes);

}  // namespace strider::protocol
