#include "common/protocol/version_negotiation.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "common/protocol/frame.hpp"

namespace strider::protocol {
namespace {

TEST(VersionNegotiation, PicksHighestCommon) {
  const std::vector<std::uint16_t> client = {1, 2, 3, 5};
  const std::vector<std::uint16_t> server = {2, 3, 4};
  const auto v = negotiate_version(client, server);
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v.value(), 3);
}

TEST(VersionNegotiation, OrderDoesNotMatter) {
  const std::vector<std::uint16_t> client = {3, 1, 2};
  const std::vector<std::uint16_t> server = {2, 1};
  EXPECT_EQ(negotiate_version(client, server).value(), 2);
}

TEST(VersionNegotiation, RefusesWithBothLists) {
  const std::vector<std::uint16_t> client = {2, 3};
  const std::vector<std::uint16_t> server = {1};
  const auto v = negotiate_version(client, server);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.errors().at(0).str(),
            "<input>: Hello attribute 'supported_versions': no common protocol version: "
            "client supports 2, 3; server supports 1");
}

TEST(VersionNegotiation, EmptyClientList) {
  const std::vector<std::uint16_t> server = {1};
  const auto v = negotiate_version({}, server);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.errors().at(0).message, "no common protocol version: client supports none; server supports 1");
}

TEST(VersionNegotiation, ThisBuildSpeaksItsRange) {
  const auto v = supported_versions();
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v.front(), kMinProtocolVersion);
  EXPECT_EQ(v.back(), kProtocolVersion);
  EXPECT_EQ(negotiate_version(v, v).value(), kProtocolVersion);
}

}  // namespace
}  // namespace strider::protocol
