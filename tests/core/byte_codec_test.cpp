// The one byte layout: little-endian integers, doubles as raw bits, u32
// length-prefixed strings; the cursor never reads past the end.
#include "common/core/byte_codec.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <vector>

namespace strider {
namespace {

TEST(ByteCodec, WritesLittleEndianFieldsAndReadsThemBackBitForBit) {
  std::vector<std::uint8_t> b;
  ByteWriter w(b);
  w.u8(0xAB);
  w.u16(0x0102);
  w.u32(0x01020304u);
  w.u64(0x0102030405060708ull);
  const double odd = std::bit_cast<double>(0x7FF8000000000123ull);  // a NaN with a payload
  w.f64(odd);
  w.f64(-0.0);
  w.string("hip");
  w.raw("MAGIC");
  ASSERT_EQ(b.size(), 1u + 2 + 4 + 8 + 8 + 8 + 4 + 3 + 5);
  EXPECT_EQ(b[1], 0x02);  // u16 low byte first
  EXPECT_EQ(b[3], 0x04);  // u32 low byte first
  EXPECT_EQ(b[7], 0x08);  // u64 low byte first

  ByteCursor r(b);
  std::uint8_t a = 0;
  std::uint16_t s = 0;
  std::uint32_t i = 0;
  std::uint64_t l = 0;
  double d1 = 0, d2 = 1;
  std::string name, magic;
  ASSERT_TRUE(r.u8(a) && r.u16(s) && r.u32(i) && r.u64(l) && r.f64(d1) && r.f64(d2) && r.str(name, 16) &&
              r.raw(5, magic));
  EXPECT_EQ(a, 0xAB);
  EXPECT_EQ(s, 0x0102);
  EXPECT_EQ(i, 0x01020304u);
  EXPECT_EQ(l, 0x0102030405060708ull);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(d1), 0x7FF8000000000123ull);
  EXPECT_TRUE(std::signbit(d2));
  EXPECT_EQ(name, "hip");
  EXPECT_EQ(magic, "MAGIC");
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(ByteCodec, AppendsToTheCallersBuffer) {
  std::vector<std::uint8_t> buf{9};
  ByteWriter w(buf);
  w.f64_array(std::vector<double>{1.5, -2.0});
  w.u64_array(std::vector<std::uint64_t>{7});
  ASSERT_EQ(buf.size(), 1u + 4 + 16 + 4 + 8);
  EXPECT_EQ(buf[0], 9);
  EXPECT_EQ(load_le(buf.data() + 1, 4), 2u);
  EXPECT_EQ(std::bit_cast<double>(load_le(buf.data() + 5, 8)), 1.5);
}

TEST(ByteCodec, TheCursorRefusesToReadPastTheEndAndConsumesNothingThen) {
  const std::vector<std::uint8_t> b{1, 2, 3};
  ByteCursor r(b);
  std::uint32_t v = 0;
  EXPECT_FALSE(r.u32(v));
  EXPECT_EQ(r.position(), 0u);
  std::uint16_t s = 0;
  EXPECT_TRUE(r.u16(s));
  EXPECT_EQ(s, 0x0201);
  EXPECT_EQ(r.take(2), nullptr);
  EXPECT_EQ(r.remaining(), 1u);
  // A length prefix over the limit, or longer than what is left, fails.
  std::vector<std::uint8_t> t;
  ByteWriter(t).string("abcdef");
  std::string out;
  EXPECT_FALSE(ByteCursor(t).str(out, 5));
  EXPECT_FALSE(ByteCursor(std::span(t).first(7)).str(out, 16));
  EXPECT_TRUE(ByteCursor(t).str(out, 6));
  EXPECT_EQ(out, "abcdef");
}

}  // namespace
}  // namespace strider
