#pragma once
// Encoding messages into frames and decoding frame bodies into messages.
// Every decode validates the whole body (lengths, limits, enum values,
// finiteness, UTF-8, no trailing bytes) and returns every problem found as
// Diagnostics with element = the message type ("ResultBatch") and
// attribute = the field ("items[2].fitness"); `file` is left empty for the
// caller to fill with the peer's address.
#include <cstdint>
#include <span>
#include <vector>

#include "common/core/result.hpp"
#include "common/protocol/frame.hpp"
#include "common/protocol/messages.hpp"

namespace strider::protocol {

// Appends one complete frame (header + body) for `message` to `out`, which
// is not cleared, so a connection can batch frames and reuse the buffer.
// Hello is always framed as kHandshakeVersion whatever `version` says.
// Precondition: `message` satisfies the limits documented in messages.hpp
// (what this side sends, its peer's decoder checks).
template <class M>
void encode_frame(const M& message, std::vector<std::uint8_t>& out,
                  std::uint16_t version = kProtocolVersion);
void encode_message(const Message& message, std::vector<std::uint8_t>& out,
                    std::uint16_t version = kProtocolVersion);

// Decodes and validates a body of type M::kType.
template <class M>
Result<M> decode(std::span<const std::uint8_t> body);

// Decodes a frame from FrameDecoder into the message its type names.
Result<Message> decode_message(const FrameView& frame);

MessageType message_type(const Message& message);

}  // namespace strider::protocol
