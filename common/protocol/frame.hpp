#pragma once
// The frame: the unit on the wire between the GA server and its simulator
// clients. Every integer is little-endian, whatever the host.
//
//   offset  size  field
//   0       4     magic, the ASCII bytes 'S' 'T' 'R' 'D'
//   4       2     protocol version of the body layout (u16)
//   6       2     message type (u16, MessageType)
//   8       4     body length in bytes (u32, at most kMaxBodyBytes)
//   12      4     CRC-32C of the body (u32)
//   16      n     body
//
// The header layout is frozen for every protocol version, so any two builds
// can at least tell each other what went wrong. See docs/protocol.md.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace strider::protocol {

inline constexpr std::array<std::uint8_t, 4> kMagic = {'S', 'T', 'R', 'D'};
inline constexpr std::size_t kHeaderBytes = 16;
// Hard limit on a body, checked before a single body byte is buffered.
inline constexpr std::uint32_t kMaxBodyBytes = 16u * 1024u * 1024u;
// Versions this build speaks. Hello is always framed as version
// kHandshakeVersion and its body layout never changes, so a server can read
// any client's Hello and pick the highest common version.
inline constexpr std::uint16_t kHandshakeVersion = 1;
// Version 2: results carry cost_of_transport_j_kg_m (version 1's layout is
// not spoken any more; its clients are told "no common protocol version").
inline constexpr std::uint16_t kMinProtocolVersion = 2;
inline constexpr std::uint16_t kProtocolVersion = 2;  // the newest this build speaks

enum class MessageType : std::uint16_t {
  kHello = 1,
  kChallenge = 2,
  kAuthResponse = 3,
  kAuthResult = 4,
  kWorkRequest = 5,
  kWorkLease = 6,
  kNoWork = 7,
  kHeartbeat = 8,
  kResultBatch = 9,
  kResultAck = 10,
  kResultReject = 11,
  kModelRequest = 12,
  kModelData = 13,
  kError = 14,
  kGoodbye = 15,
};

// True for the values listed in MessageType.
bool is_known_message_type(std::uint16_t value);
// "WorkLease" etc.; "unknown" for values outside MessageType.
std::string_view message_type_name(MessageType type);

struct FrameHeader {
  std::uint16_t version = kProtocolVersion;
  MessageType type = MessageType::kGoodbye;
  std::uint32_t body_bytes = 0;
  std::uint32_t checksum = 0;  // CRC-32C of the body
};

// A complete, verified frame. `body` points into the decoder's buffer.
struct FrameView {
  std::uint16_t version = kProtocolVersion;
  MessageType type = MessageType::kGoodbye;
  std::span<const std::uint8_t> body;
};

// Appends a complete frame (header + body) to `out`.
// Precondition: body.size() <= kMaxBodyBytes.
void append_frame(std::vector<std::uint8_t>& out, MessageType type,
                  std::span<const std::uint8_t> body, std::uint16_t version = kProtocolVersion);

// Frame building in place, so a message body is written straight into the
// output buffer: begin_frame reserves the header at out.size() and returns
// its offset; the caller appends the body; end_frame fills the header in.
// Precondition for end_frame: the body appended is at most kMaxBodyBytes.
std::size_t begin_frame(std::vector<std::uint8_t>& out);
void end_frame(std::vector<std::uint8_t>& out, std::size_t header_offset, MessageType type,
               std::uint16_t version = kProtocolVersion);

}  // namespace strider::protocol
