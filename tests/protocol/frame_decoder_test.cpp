#include "common/protocol/frame_decoder.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/protocol/crc32c.hpp"

namespace strider::protocol {
namespace {

using Bytes = std::vector<std::uint8_t>;

struct Decoded {
  std::uint16_t version;
  MessageType type;
  Bytes body;
  bool operator==(const Decoded&) const = default;
};

// Feeds `stream` in chunks of `chunk` bytes, collecting every frame.
std::vector<Decoded> decode_stream(FrameDecoder& decoder, const Bytes& stream, std::size_t chunk) {
  std::vector<Decoded> frames;
  std::span<const std::uint8_t> rest(stream);
  while (!rest.empty() && !decoder.failed()) {
    const std::size_t used = decoder.feed(rest.first(std::min(chunk, rest.size())));
    rest = rest.subspan(used);
    if (auto f = decoder.frame()) frames.push_back({f->version, f->type, Bytes(f->body.begin(), f->body.end())});
  }
  return frames;
}

Bytes frame(MessageType type, const Bytes& body, std::uint16_t version = kProtocolVersion) {
  Bytes out;
  append_frame(out, type, body, version);
  return out;
}

void put_le(Bytes& b, std::size_t at, std::uint32_t v, int n) {
  for (int i = 0; i < n; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::string error_of(const Bytes& stream, std::size_t chunk = 4096) {
  FrameDecoder decoder;
  decode_stream(decoder, stream, chunk);
  return decoder.failed() ? decoder.error()->str() : "no error";
}

TEST(FrameDecoder, HeaderLayoutIsLittleEndian) {
  const Bytes f = frame(MessageType::kWorkRequest, {0xAA, 0xBB, 0xCC});
  ASSERT_EQ(f.size(), kHeaderBytes + 3);
  EXPECT_EQ(Bytes(f.begin(), f.begin() + 4), (Bytes{'S', 'T', 'R', 'D'}));
  EXPECT_EQ(f[4], kProtocolVersion);  // the version, low byte first
  EXPECT_EQ(f[5], 0);
  EXPECT_EQ(f[6], 5);  // WorkRequest
  EXPECT_EQ(f[7], 0);
  EXPECT_EQ(f[8], 3);  // body length
  EXPECT_EQ(f[9] | f[10] | f[11], 0);
  const Bytes body = {0xAA, 0xBB, 0xCC};
  const std::uint32_t crc = crc32c(body);
  EXPECT_EQ(std::uint32_t(f[12]) | std::uint32_t(f[13]) << 8 | std::uint32_t(f[14]) << 16 |
                std::uint32_t(f[15]) << 24,
            crc);
}

TEST(FrameDecoder, RoundTripsSeveralFramesInOneChunk) {
  Bytes stream;
  for (const Bytes& f : {frame(MessageType::kHello, {1, 2, 3}), frame(MessageType::kGoodbye, {}),
                         frame(MessageType::kWorkLease, Bytes(1000, 7))})
    stream.insert(stream.end(), f.begin(), f.end());
  FrameDecoder decoder;
  const auto frames = decode_stream(decoder, stream, stream.size());
  ASSERT_FALSE(decoder.failed()) << decoder.error()->str();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0], (Decoded{kProtocolVersion, MessageType::kHello, {1, 2, 3}}));
  EXPECT_EQ(frames[1], (Decoded{kProtocolVersion, MessageType::kGoodbye, {}}));
  EXPECT_EQ(frames[2], (Decoded{kProtocolVersion, MessageType::kWorkLease, Bytes(1000, 7)}));
  EXPECT_EQ(decoder.stream_offset(), stream.size());
  EXPECT_FALSE(decoder.finish().has_value());
}

TEST(FrameDecoder, ByteAtATimeGivesSameFrames) {
  Bytes stream;
  for (std::uint8_t i = 0; i < 20; ++i) {
    const Bytes f = frame(static_cast<MessageType>(1 + i % 15), Bytes(i * 13u, i));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  FrameDecoder whole, single, odd;
  const auto a = decode_stream(whole, stream, stream.size());
  const auto b = decode_stream(single, stream, 1);
  const auto c = decode_stream(odd, stream, 7);
  EXPECT_EQ(a.size(), 20u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  EXPECT_FALSE(single.failed());
}

TEST(FrameDecoder, FeedStopsAtFrameEnd) {
  Bytes stream = frame(MessageType::kNoWork, {1, 2, 3, 4});
  const Bytes second = frame(MessageType::kGoodbye, {});
  stream.insert(stream.end(), second.begin(), second.end());
  FrameDecoder decoder;
  EXPECT_EQ(decoder.feed(stream), kHeaderBytes + 4);
  ASSERT_TRUE(decoder.frame().has_value());
  EXPECT_EQ(decoder.frame()->type, MessageType::kNoWork);
  EXPECT_EQ(decoder.feed(std::span<const std::uint8_t>(stream).subspan(kHeaderBytes + 4)), kHeaderBytes);
  ASSERT_TRUE(decoder.frame().has_value());
  EXPECT_EQ(decoder.frame()->type, MessageType::kGoodbye);
  EXPECT_EQ(decoder.feed({}), 0u);
  EXPECT_FALSE(decoder.frame().has_value());  // discarded by the next feed
}

TEST(FrameDecoder, BadMagicPrintable) {
  const std::string http = "GET / HTTP/1.1\r\nHost: x\r\n\r\n";
  EXPECT_EQ(error_of(Bytes(http.begin(), http.end())),
            "<input>: frame at byte 0 attribute 'magic': bad magic: expected 'STRD' got 'GET '");
}

TEST(FrameDecoder, BadMagicBinaryFailsAfterFourBytes) {
  FrameDecoder decoder;
  const Bytes garbage = {0x16, 0x03, 0x01, 0x00};  // a TLS ClientHello's start
  EXPECT_EQ(decoder.feed(garbage), 4u);
  ASSERT_TRUE(decoder.failed());
  EXPECT_EQ(decoder.error()->str(),
            "<input>: frame at byte 0 attribute 'magic': bad magic: expected 'STRD' got bytes 16 03 01 00");
  EXPECT_EQ(decoder.feed(garbage), 0u);  // terminal
}

TEST(FrameDecoder, WrongVersion) {
  Bytes f = frame(MessageType::kGoodbye, {});
  put_le(f, 4, 7, 2);
  // A new decoder accepts the handshake's version (1) up to this build's (2).
  EXPECT_EQ(error_of(f),
            "<input>: frame at byte 0 attribute 'version': unsupported protocol version 7 (supported: 1 to 2)");
  FrameDecoder ranged(FrameDecoderOptions{1, 3, kMaxBodyBytes});
  put_le(f, 4, 0, 2);
  decode_stream(ranged, f, 1);
  EXPECT_EQ(ranged.error()->message, "unsupported protocol version 0 (supported: 1 to 3)");
}

TEST(FrameDecoder, SetVersionsAppliesToLaterFrames) {
  FrameDecoder decoder(FrameDecoderOptions{1, 2, kMaxBodyBytes});
  EXPECT_EQ(decode_stream(decoder, frame(MessageType::kGoodbye, {}, 1), 100).size(), 1u);
  decoder.set_versions(2, 2);
  decode_stream(decoder, frame(MessageType::kGoodbye, {}, 1), 100);
  ASSERT_TRUE(decoder.failed());
  EXPECT_EQ(decoder.error()->str(),
            "<input>: frame at byte 16 attribute 'version': unsupported protocol version 1 (supported: 2)");
}

TEST(FrameDecoder, UnknownType) {
  Bytes f = frame(MessageType::kGoodbye, {});
  put_le(f, 6, 99, 2);
  EXPECT_EQ(error_of(f), "<input>: frame at byte 0 attribute 'type': unknown message type 99");
  put_le(f, 6, 0, 2);
  EXPECT_EQ(error_of(f, 1), "<input>: frame at byte 0 attribute 'type': unknown message type 0");
}

TEST(FrameDecoder, OversizedLengthRefusedBeforeBody) {
  Bytes f = frame(MessageType::kWorkLease, {});
  put_le(f, 8, kMaxBodyBytes + 1, 4);
  FrameDecoder decoder;
  // Only the first 12 header bytes: the length alone condemns the frame.
  EXPECT_EQ(decoder.feed(std::span<const std::uint8_t>(f).first(12)), 12u);
  ASSERT_TRUE(decoder.failed());
  EXPECT_EQ(decoder.error()->str(),
            "<input>: frame at byte 0 attribute 'length': body length 16777217 bytes exceeds the maximum of 16777216");
  put_le(f, 8, 0xFFFFFFFFu, 4);
  EXPECT_EQ(error_of(f), "<input>: frame at byte 0 attribute 'length': body length 4294967295 bytes exceeds the maximum of 16777216");
}

TEST(FrameDecoder, MemoryFollowsBytesReceivedNotBytesAnnounced) {
  const Bytes f = frame(MessageType::kModelData, Bytes(kMaxBodyBytes, 0x5A));
  FrameDecoder decoder;
  std::span<const std::uint8_t> rest(f);
  rest = rest.subspan(decoder.feed(rest.first(kHeaderBytes + 1000)));
  EXPECT_FALSE(decoder.failed());
  EXPECT_LE(decoder.buffer_capacity(), 1000u);  // 16 MiB announced, 1000 bytes held
  while (!rest.empty()) {
    rest = rest.subspan(decoder.feed(rest.first(std::min<std::size_t>(rest.size(), 65536))));
    EXPECT_LE(decoder.buffer_capacity(), kMaxBodyBytes);
  }
  ASSERT_TRUE(decoder.frame().has_value());
  EXPECT_EQ(decoder.frame()->body.size(), kMaxBodyBytes);
  decoder.feed({});
  EXPECT_EQ(decoder.buffer_capacity(), 0u);  // a rare big buffer is not kept
}

TEST(FrameDecoder, ExactlyMaximumLengthIsAccepted) {
  FrameDecoder decoder(FrameDecoderOptions{kProtocolVersion, kProtocolVersion, 1000});
  EXPECT_EQ(decode_stream(decoder, frame(MessageType::kModelData, Bytes(1000, 1)), 333).size(), 1u);
  EXPECT_EQ(error_of(frame(MessageType::kModelData, Bytes(1001, 1))), "no error");  // default limit
  FrameDecoder small(FrameDecoderOptions{kProtocolVersion, kProtocolVersion, 1000});
  decode_stream(small, frame(MessageType::kModelData, Bytes(1001, 1)), 333);
  EXPECT_EQ(small.error()->message, "body length 1001 bytes exceeds the maximum of 1000");
}

TEST(FrameDecoder, ChecksumMismatch) {
  Bytes f = frame(MessageType::kHeartbeat, {1, 2, 3, 4});
  const std::uint32_t good = crc32c(Bytes{1, 2, 3, 4});
  f.back() ^= 0x40;
  const std::uint32_t bad = crc32c(Bytes{1, 2, 3, 4 ^ 0x40});
  char expected[200];
  std::snprintf(expected, sizeof expected,
                "<input>: frame at byte 0 attribute 'checksum': checksum mismatch: header says 0x%08x, body has 0x%08x",
                good, bad);
  EXPECT_EQ(error_of(f), expected);
  EXPECT_EQ(error_of(f, 1), expected);
}

TEST(FrameDecoder, ErrorNamesOffsetOfFrame) {
  Bytes stream = frame(MessageType::kNoWork, {0, 0, 0, 0});
  stream.push_back('X');
  stream.insert(stream.end(), {'Y', 'Z', 'W'});
  EXPECT_EQ(error_of(stream, 3), "<input>: frame at byte 20 attribute 'magic': bad magic: expected 'STRD' got 'XYZW'");
}

TEST(FrameDecoder, TruncatedStream) {
  const Bytes f = frame(MessageType::kWorkRequest, {1, 0, 0, 0});
  FrameDecoder in_header;
  in_header.feed(std::span<const std::uint8_t>(f).first(5));
  EXPECT_EQ(in_header.finish()->str(),
            "<input>: frame at byte 0 attribute 'header': stream ended inside a frame header: 5 of 16 bytes");
  FrameDecoder in_body;
  in_body.feed(std::span<const std::uint8_t>(f).first(18));
  EXPECT_EQ(in_body.finish()->str(),
            "<input>: frame at byte 0 attribute 'body': stream ended inside a WorkRequest body: 2 of 4 bytes");
  FrameDecoder clean;
  clean.feed(f);
  EXPECT_FALSE(clean.finish().has_value());
}

}  // namespace
}  // namespace strider::protocol
