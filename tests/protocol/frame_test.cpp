#include "common/protocol/frame.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace strider::protocol {
namespace {

TEST(Frame, TypeNamesAndKnownRange) {
  EXPECT_EQ(message_type_name(MessageType::kHello), "Hello");
  EXPECT_EQ(message_type_name(MessageType::kResultBatch), "ResultBatch");
  EXPECT_EQ(message_type_name(MessageType::kGoodbye), "Goodbye");
  EXPECT_EQ(message_type_name(static_cast<MessageType>(99)), "unknown");
  EXPECT_FALSE(is_known_message_type(0));
  for (std::uint16_t t = 1; t <= 15; ++t) EXPECT_TRUE(is_known_message_type(t)) << t;
  EXPECT_FALSE(is_known_message_type(16));
}

TEST(Frame, EmptyBodyFrameIsHeaderOnly) {
  std::vector<std::uint8_t> out = {0xEE};  // appended after existing bytes
  append_frame(out, MessageType::kGoodbye, {}, 3);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{0xEE, 'S', 'T', 'R', 'D', 3, 0, 15, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
}

}  // namespace
}  // namespace strider::protocol
