#include "common/protocol/frame.hpp"

#include <cassert>
#include <cstring>

#include "common/protocol/crc32c.hpp"

namespace strider::protocol {
namespace {

void store_le(std::uint8_t* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace

bool is_known_message_type(std::uint16_t value) {
  return value >= static_cast<std::uint16_t>(MessageType::kHello) &&
         value <= static_cast<std::uint16_t>(MessageType::kGoodbye);
}

std::string_view message_type_name(MessageType type) {
  switch (type) {
    case MessageType::kHello: return "Hello";
    case MessageType::kChallenge: return "Challenge";
    case MessageType::kAuthResponse: return "AuthResponse";
    case MessageType::kAuthResult: return "AuthResult";
    case MessageType::kWorkRequest: return "WorkRequest";
    case MessageType::kWorkLease: return "WorkLease";
    case MessageType::kNoWork: return "NoWork";
    case MessageType::kHeartbeat: return "Heartbeat";
    case MessageType::kResultBatch: return "ResultBatch";
    case MessageType::kResultAck: return "ResultAck";
    case MessageType::kResultReject: return "ResultReject";
    case MessageType::kModelRequest: return "ModelRequest";
    case MessageType::kModelData: return "ModelData";
    case MessageType::kError: return "Error";
    case MessageType::kGoodbye: return "Goodbye";
  }
  return "unknown";
}

std::size_t begin_frame(std::vector<std::uint8_t>& out) {
  const std::size_t offset = out.size();
  out.resize(offset + kHeaderBytes);
  return offset;
}

void end_frame(std::vector<std::uint8_t>& out, std::size_t header_offset, MessageType type,
               std::uint16_t version) {
  assert(out.size() >= header_offset + kHeaderBytes);
  const std::size_t body_bytes = out.size() - header_offset - kHeaderBytes;
  assert(body_bytes <= kMaxBodyBytes);
  std::uint8_t* h = out.data() + header_offset;
  const std::uint32_t crc =
      crc32c(std::span<const std::uint8_t>(h + kHeaderBytes, body_bytes));
  std::memcpy(h, kMagic.data(), kMagic.size());
  store_le(h + 4, version, 2);
  store_le(h + 6, static_cast<std::uint16_t>(type), 2);
  store_le(h + 8, body_bytes, 4);
  store_le(h + 12, crc, 4);
}

void append_frame(std::vector<std::uint8_t>& out, MessageType type,
                  std::span<const std::uint8_t> body, std::uint16_t version) {
  const std::size_t offset = begin_frame(out);
  out.insert(out.end(), body.begin(), body.end());
  end_frame(out, offset, type, version);
}

}  // namespace strider::protocol
