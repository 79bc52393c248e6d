#include "common/protocol/crc32c.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <string_view>
#include <vector>

namespace strider::protocol {
namespace {

std::uint32_t crc_of(std::string_view s) {
  return crc32c(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
}

TEST(Crc32c, CheckValue) { EXPECT_EQ(crc_of("123456789"), 0xE3069283u); }

TEST(Crc32c, EmptyIsZero) { EXPECT_EQ(crc_of(""), 0u); }

// RFC 3720 (iSCSI), appendix B.4.
TEST(Crc32c, Rfc3720Vectors) {
  std::array<std::uint8_t, 32> b{};
  b.fill(0x00);
  EXPECT_EQ(crc32c(b), 0x8A9136AAu);
  b.fill(0xFF);
  EXPECT_EQ(crc32c(b), 0x62A8AB43u);
  for (std::size_t i = 0; i < 32; ++i) b[i] = static_cast<std::uint8_t>(i);
  EXPECT_EQ(crc32c(b), 0x46DD794Eu);
  for (std::size_t i = 0; i < 32; ++i) b[i] = static_cast<std::uint8_t>(31 - i);
  EXPECT_EQ(crc32c(b), 0x113FDB5Cu);
}

// The slicing-by-8 path against a bit-at-a-time reference, at every
// length and alignment around the 8-byte steps.
TEST(Crc32c, MatchesBitwiseReference) {
  auto reference = [](std::span<const std::uint8_t> bytes) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::uint8_t byte : bytes) {
      c ^= byte;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    }
    return ~c;
  };
  std::vector<std::uint8_t> data(100);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 37 + 11);
  for (std::size_t offset = 0; offset < 8; ++offset)
    for (std::size_t n = 0; n + offset <= data.size(); ++n) {
      const std::span<const std::uint8_t> s(data.data() + offset, n);
      ASSERT_EQ(crc32c(s), reference(s)) << "offset " << offset << " length " << n;
    }
}

TEST(Crc32c, ExtendEqualsWhole) {
  const std::string_view text = "The quick brown fox jumps over the lazy dog";
  const auto* p = reinterpret_cast<const std::uint8_t*>(text.data());
  const std::span<const std::uint8_t> all(p, text.size());
  for (std::size_t split = 0; split <= text.size(); ++split)
    EXPECT_EQ(crc32c_extend(crc32c(all.first(split)), all.subspan(split)), crc32c(all));
  EXPECT_EQ(crc32c(all), 0x22620404u);
}

}  // namespace
}  // namespace strider::protocol
