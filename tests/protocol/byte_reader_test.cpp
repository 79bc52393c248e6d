#include "common/protocol/byte_reader.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "common/core/byte_codec.hpp"

namespace strider::protocol {
namespace {

TEST(ByteReader, FieldPaths) {
  EXPECT_EQ((Field{"lease_id"}).str(), "lease_id");
  EXPECT_EQ((Field{"items", 3}).str(), "items[3]");
  EXPECT_EQ((Field{"items", 3, "genome"}).str(), "items[3].genome");
}

TEST(ByteReader, ReadsWhatWriterWrote) {
  std::vector<std::uint8_t> b;
  ByteWriter w(b);
  w.u8(0xAB);
  w.u16(0xBEEF);
  w.u32(0xDEADBEEF);
  w.u64(0x0102030405060708ull);
  w.f64(-2.5);
  w.string("hé");
  w.boolean(true);
  EXPECT_EQ(b.size(), 1u + 2 + 4 + 8 + 8 + 4 + 3 + 1);
  EXPECT_EQ(b[3], 0xEF);  // u32 low byte first
  ByteReader r(b, "Test");
  EXPECT_EQ(r.u8({"a"}), 0xAB);
  EXPECT_EQ(r.u16({"b"}), 0xBEEF);
  EXPECT_EQ(r.u32({"c"}), 0xDEADBEEFu);
  EXPECT_EQ(r.u64({"d"}), 0x0102030405060708ull);
  EXPECT_EQ(r.f64({"e"}), -2.5);
  EXPECT_EQ(r.string({"f"}, 10), "hé");
  EXPECT_TRUE(r.boolean({"g"}));
  r.finish();
  EXPECT_TRUE(r.ok());
}

TEST(ByteReader, StructuralErrorStopsReading) {
  const std::vector<std::uint8_t> b = {1, 2};
  ByteReader r(b, "Test");
  EXPECT_EQ(r.u32({"x"}), 0u);
  EXPECT_EQ(r.u8({"y"}), 0u);  // nothing more recorded
  r.finish();
  const auto errors = r.take_errors();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].str(), "<input>: Test attribute 'x': body truncated: field needs 4 bytes, 2 left");
}

TEST(ByteReader, Utf8Validation) {
  EXPECT_TRUE(valid_utf8(""));
  EXPECT_TRUE(valid_utf8("plain ascii"));
  EXPECT_TRUE(valid_utf8("\xC3\xA9"));              // é
  EXPECT_TRUE(valid_utf8("\xE2\x82\xAC"));          // €
  EXPECT_TRUE(valid_utf8("\xF0\x9F\xA6\x96"));      // 🦖
  EXPECT_FALSE(valid_utf8("\x80"));                 // lone continuation
  EXPECT_FALSE(valid_utf8("\xC0\xAF"));             // overlong '/'
  EXPECT_FALSE(valid_utf8("\xE0\x80\xAF"));         // overlong, 3 bytes
  EXPECT_FALSE(valid_utf8("\xED\xA0\x80"));         // surrogate U+D800
  EXPECT_FALSE(valid_utf8("\xF4\x90\x80\x80"));     // above U+10FFFF
  EXPECT_FALSE(valid_utf8("\xE2\x82"));             // truncated
  EXPECT_FALSE(valid_utf8("\xC3\x28"));             // bad continuation
}

}  // namespace
}  // namespace strider::protocol
