#include "common/protocol/auth.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace strider::protocol {
namespace {

std::string hex(const Mac& mac) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  for (std::uint8_t b : mac) {
    s += kDigits[b >> 4];
    s += kDigits[b & 0xF];
  }
  return s;
}

std::span<const std::uint8_t> bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// RFC 4231 test case 1.
TEST(Auth, HmacSha256Rfc4231Case1) {
  const std::vector<std::uint8_t> key(20, 0x0b);
  EXPECT_EQ(hex(hmac_sha256(key, bytes("Hi There"))),
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
}

// RFC 4231 test case 2 (a key shorter than the block).
TEST(Auth, HmacSha256Rfc4231Case2) {
  EXPECT_EQ(hex(hmac_sha256(bytes("Jefe"), bytes("what do ya want for nothing?"))),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
}

// The MAC input is exactly server_nonce || client_nonce || client_id.
TEST(Auth, AuthMacCoversNoncesAndClientId) {
  Nonce server{}, client{};
  for (std::size_t i = 0; i < kNonceBytes; ++i) {
    server[i] = static_cast<std::uint8_t>(i);
    client[i] = static_cast<std::uint8_t>(0xA0 + i);
  }
  std::vector<std::uint8_t> data(server.begin(), server.end());
  data.insert(data.end(), client.begin(), client.end());
  const std::string id = "node-07";
  data.insert(data.end(), id.begin(), id.end());
  EXPECT_EQ(compute_auth_mac("s3cret-token", server, client, id), hmac_sha256(bytes("s3cret-token"), data));
}

TEST(Auth, VerifyAcceptsRightTokenRefusesWrong) {
  const Nonce server = make_nonce().value();
  const Nonce client = make_nonce().value();
  const Mac mac = compute_auth_mac("correct horse battery staple", server, client, "node-1");
  EXPECT_TRUE(verify_auth_mac("correct horse battery staple", server, client, "node-1", mac));
  EXPECT_FALSE(verify_auth_mac("correct horse battery stapla", server, client, "node-1", mac));
  EXPECT_FALSE(verify_auth_mac("correct horse battery staple", server, client, "node-2", mac));
  EXPECT_FALSE(verify_auth_mac("correct horse battery staple", client, server, "node-1", mac));
  Mac flipped = mac;
  flipped[31] ^= 1;
  EXPECT_FALSE(verify_auth_mac("correct horse battery staple", server, client, "node-1", flipped));
}

TEST(Auth, EmptyTokenNeverVerifies) {
  const Nonce n{};
  EXPECT_FALSE(verify_auth_mac("", n, n, "x", compute_auth_mac("", n, n, "x")));
}

TEST(Auth, NoncesDiffer) {
  // 256 random bits: equal nonces mean the CSPRNG is broken.
  EXPECT_NE(make_nonce().value(), make_nonce().value());
}

}  // namespace
}  // namespace strider::protocol
