#pragma once
// FrameDecoder: turns a byte stream, in whatever chunks a socket delivers it,
// into verified frames. It checks each header field as soon as its bytes
// arrive (so garbage is refused after 4 bytes, not 16), checks the body
// length against the maximum before buffering any body byte, and verifies
// the CRC-32C before handing a frame out. Any error is terminal: a stream
// that has gone wrong once cannot be resynchronised, the connection must be
// closed. Memory held: at most one body, so at most max_body_bytes, and it
// grows only with the body bytes actually received.
//
//   FrameDecoder decoder;
//   while (!input.empty() && !decoder.failed()) {
//     input = input.subspan(decoder.feed(input));
//     if (auto frame = decoder.frame()) handle(*frame);
//   }
//   if (decoder.failed()) close_with(decoder.error()->str());
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "common/core/diagnostic.hpp"
#include "common/protocol/frame.hpp"

namespace strider::protocol {

struct FrameDecoderOptions {
  // Header versions accepted: from the handshake's (a Hello is framed with
  // it) until the session narrows the range to the negotiated version.
  std::uint16_t min_version = kHandshakeVersion;
  std::uint16_t max_version = kProtocolVersion;
  std::uint32_t max_body_bytes = kMaxBodyBytes;  // precondition: <= kMaxBodyBytes
};

class FrameDecoder {
 public:
  FrameDecoder() = default;
  explicit FrameDecoder(FrameDecoderOptions options) : options_(options) {}

  // Consumes a prefix of `bytes`, stopping right after the end of a frame so
  // that at most one frame completes per call. Returns the bytes consumed;
  // 0 only when `bytes` is empty or the decoder has failed. A frame that
  // completed on an earlier call is discarded first.
  std::size_t feed(std::span<const std::uint8_t> bytes);

  // The frame completed by the last feed(), valid until the next feed().
  std::optional<FrameView> frame() const;

  bool failed() const { return error_.has_value(); }
  // The terminal error, or nullptr.
  const Diagnostic* error() const { return error_ ? &*error_ : nullptr; }

  // Call when the peer closed the stream: an error if it ended inside a
  // frame ("stream ended inside a frame header: 5 of 16 bytes"), or the
  // earlier terminal error, or nullopt on a clean end.
  std::optional<Diagnostic> finish();

  // Bytes reserved for the body being received (for tests and monitoring).
  std::size_t buffer_capacity() const { return body_.capacity(); }

  // Bytes consumed so far over the whole stream.
  std::uint64_t stream_offset() const { return stream_offset_; }

  // Changes the versions accepted from the next frame on (after version
  // negotiation). Precondition: min_version <= max_version.
  void set_versions(std::uint16_t min_version, std::uint16_t max_version);

 private:
  void fail(const char* field, std::string message);
  void check_header_prefix(std::size_t before, std::size_t after);

  FrameDecoderOptions options_;
  std::array<std::uint8_t, kHeaderBytes> header_bytes_{};
  std::size_t header_filled_ = 0;
  FrameHeader header_;
  std::vector<std::uint8_t> body_;  // capacity reused across frames
  bool frame_ready_ = false;
  std::uint64_t stream_offset_ = 0;
  std::uint64_t frame_start_ = 0;  // stream offset of the current frame
  std::optional<Diagnostic> error_;
};

}  // namespace strider::protocol
