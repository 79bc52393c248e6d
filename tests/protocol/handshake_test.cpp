// The handshake of docs/protocol.md end to end, through frames, with both
// sides' decisions made by the library's helpers.
#include <gtest/gtest.h>

#include <vector>

#include "common/protocol/auth.hpp"
#include "common/protocol/frame_decoder.hpp"
#include "common/protocol/message_codec.hpp"
#include "common/protocol/version_negotiation.hpp"

namespace strider::protocol {
namespace {

template <class M>
M deliver(const M& m, std::uint16_t version = kProtocolVersion) {
  std::vector<std::uint8_t> wire;
  encode_frame(m, wire, version);
  FrameDecoder decoder;
  decoder.feed(wire);
  const auto msg = decode_message(*decoder.frame());
  return std::get<M>(msg.value());
}

bool handshake(std::string_view client_token, std::string_view server_token) {
  const Hello hello = deliver(Hello{{kProtocolVersion}, "node-3", 4, "gcc 12.2.0; ODE 0.16.2"});
  const auto version = negotiate_version(hello.supported_versions, supported_versions());
  EXPECT_TRUE(version.ok());
  const Challenge challenge = deliver(Challenge{version.value(), make_nonce().value()});
  const Nonce client_nonce = make_nonce().value();
  const AuthResponse response = deliver(
      AuthResponse{client_nonce, compute_auth_mac(client_token, challenge.server_nonce, client_nonce, "node-3")},
      challenge.protocol_version);
  return verify_auth_mac(server_token, challenge.server_nonce, response.client_nonce, hello.client_id,
                         response.mac);
}

TEST(Handshake, SharedTokenAuthenticates) { EXPECT_TRUE(handshake("cluster-token-1", "cluster-token-1")); }

TEST(Handshake, WrongTokenIsRefused) { EXPECT_FALSE(handshake("cluster-token-2", "cluster-token-1")); }

TEST(Handshake, TokenNeverOnTheWire) {
  const std::string token = "cluster-token-secret";
  std::vector<std::uint8_t> wire;
  encode_frame(Hello{{1}, "node-3", 4, "gcc"}, wire);
  const Nonce n = make_nonce().value();
  encode_frame(AuthResponse{n, compute_auth_mac(token, n, n, "node-3")}, wire);
  const std::string bytes(wire.begin(), wire.end());
  EXPECT_EQ(bytes.find(token), std::string::npos);
}

}  // namespace
}  // namespace strider::protocol
