// libFuzzer target: arbitrary bytes through the FrameDecoder (in chunks whose
// sizes the input chooses) and through every message decoder, checking that
// nothing crashes, over-reads or leaks, and that whatever decodes re-encodes
// to a frame that decodes to the same message.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "common/protocol/frame_decoder.hpp"
#include "common/protocol/message_codec.hpp"

namespace {

using namespace strider::protocol;

void check_round_trip(const Message& message) {
  std::vector<std::uint8_t> bytes;
  encode_message(message, bytes);
  FrameDecoder decoder;
  const std::size_t used = decoder.feed(bytes);
  const auto frame = decoder.frame();
  if (used != bytes.size() || !frame) std::abort();
  const auto again = decode_message(*frame);
  if (!again.ok() || !(again.value() == message)) std::abort();
}

void decode_every_type(std::span<const std::uint8_t> body) {
  for (std::uint16_t t = 1; t <= static_cast<std::uint16_t>(MessageType::kGoodbye); ++t) {
    const FrameView view{kProtocolVersion, static_cast<MessageType>(t), body};
    const auto message = decode_message(view);
    if (message.ok()) check_round_trip(message.value());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  // The first byte picks the chunk size, so split headers are exercised.
  const std::size_t chunk = size > 0 ? std::size_t(data[0] % 17) + 1 : 1;
  FrameDecoder decoder;
  std::span<const std::uint8_t> rest = input;
  while (!rest.empty() && !decoder.failed()) {
    const std::size_t used = decoder.feed(rest.first(std::min(chunk, rest.size())));
    if (used == 0 && !decoder.failed()) std::abort();
    rest = rest.subspan(used);
    if (auto frame = decoder.frame()) {
      const auto message = decode_message(*frame);
      if (message.ok()) check_round_trip(message.value());
    }
  }
  (void)decoder.finish();
  // Also the raw input as a body of every type (most inputs never get past
  // the magic check, so this is where the message decoders are explored).
  decode_every_type(input.size() > 1 ? input.subspan(1) : input);
  return 0;
}
