// The server's front door: listen address and token checks, the handshake,
// and every kind of bad input, each followed by a check that a well-behaved
// client is still served.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "common/protocol/crc32c.hpp"
#include "server/coordinator/wire_ids.hpp"
#include "server/net/listen_address.hpp"
#include "tests/server/server_harness.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::server {
namespace {

using namespace testing;
using store::testing::TempDir;
const std::string kToken = "0123456789abcdef-cluster";

void expect_served(unsigned short port, const std::string& token = "") {
  FakeClient good(port);
  auto auth = good.handshake(token, "good-client");
  ASSERT_TRUE(auth && auth->ok) << good.last_unexpected;
  auto lease = good.lease();
  ASSERT_TRUE(lease.has_value()) << good.last_unexpected;
  good.send(FakeClient::evaluate(*lease));
  auto ack = good.receive_as<protocol::ResultAck>();
  ASSERT_TRUE(ack.has_value()) << good.last_unexpected;
  EXPECT_EQ(ack->individual_ids.size(), lease->items.size());
}

struct Fixture {
  TempDir dir;
  std::string path = dir.file("server.db");
  std::int64_t run = create_run(path, small_params(40, 50), 11);
};

TEST(WireIds, RoundTrip) {
  const IndividualKey k{5, 1000, 999999, true};
  EXPECT_EQ(decode_individual(encode_individual(k)), k);
  EXPECT_EQ(encode_individual({1, 2, 3, false}), (std::uint64_t{1} << 40) | (2u << 20) | 3u);
  EXPECT_EQ(lease_run(first_lease_id(77)), 77);
  EXPECT_TRUE(is_side_lease(kSideBit | 5));
}

TEST(ServerConfig, ListenAddresses) {
  auto a = parse_listen_address("127.0.0.1:7000");
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(endpoint_text(a.value()), "127.0.0.1:7000");
  EXPECT_EQ(endpoint_text(parse_listen_address("[::1]:0").value()), "[::1]:0");
  EXPECT_EQ(parse_listen_address("localhost").errors()[0].str(),
            "--listen: 'localhost': expected ADDR:PORT, e.g. 127.0.0.1:7000");
  EXPECT_EQ(parse_listen_address("127.0.0.1:70000").errors()[0].str(),
            "--listen: '127.0.0.1:70000': port must be a number from 0 to 65535");
  EXPECT_EQ(parse_listen_address("example.org:7").errors()[0].str(),
            "--listen: 'example.org:7': 'example.org' is not an IP address");
}

TEST(ServerConfig, NonLoopbackWithoutTokenIsRefused) {
  Fixture f;
  auto o = test_options();
  o.listen = "0.0.0.0:0";
  InProcessServer server(f.path, o);
  EXPECT_EQ(server.error,
            "--listen: refusing to listen on 0.0.0.0:0 without a token: any host that can reach it could submit "
            "results; give --token-file FILE, or listen on 127.0.0.1");
}

TEST(ServerHandshake, TokenAcceptedRefusedAndNoTokenOnLoopback) {
  Fixture f;
  auto o = test_options();
  o.token = kToken;
  {
    InProcessServer server(f.path, o);
    ASSERT_TRUE(server.error.empty()) << server.error;
    FakeClient right(server.port);
    auto ok = right.handshake(kToken, "node-1");
    ASSERT_TRUE(ok.has_value()) << right.last_unexpected;
    EXPECT_TRUE(ok->ok);
    EXPECT_EQ(ok->reason, "");

    FakeClient wrong(server.port);
    auto refused = wrong.handshake("not-the-token-at-all", "node-2");
    ASSERT_TRUE(refused.has_value()) << wrong.last_unexpected;
    EXPECT_FALSE(refused->ok);
    EXPECT_EQ(refused->reason, "authentication failed: wrong token for client 'node-2'");
    EXPECT_TRUE(wrong.closed_by_server());
    EXPECT_TRUE(eventually([&] { return server.log.contains("handshake refused: authentication failed: wrong token for client 'node-2'"); }));
    expect_served(server.port, kToken);
  }
  {
    InProcessServer server(f.path);  // no token: loopback, any MAC accepted
    FakeClient any(server.port);
    auto ok = any.handshake("whatever", "node-3");
    ASSERT_TRUE(ok.has_value());
    EXPECT_TRUE(ok->ok);
    expect_served(server.port);
  }
}

struct BadInputCase {
  std::string name;
  std::function<void(FakeClient&)> script;
  protocol::ErrorCode code;
  std::string text;
};

// A script that sends `bytes` as they are, framed or not.
std::function<void(FakeClient&)> sends_raw(std::vector<std::uint8_t> bytes) {
  return [bytes](FakeClient& c) { c.send_raw(bytes); };
}

TEST(ServerBadInput, EachIsAnsweredLoggedAndClosed) {
  Fixture f;
  InProcessServer server(f.path);
  ASSERT_TRUE(server.error.empty()) << server.error;
  const std::vector<BadInputCase> cases = {
      {"garbage", sends_raw({'G', 'E', 'T', ' ', '/', ' ', 'H', 'T', 'T', 'P'}),
       protocol::ErrorCode::kProtocolError, "frame at byte 0 attribute 'magic': bad magic: expected 'STRD' got 'GET '"},
      {"oversized", sends_raw({'S', 'T', 'R', 'D', 1, 0, 5, 0, 0x01, 0x00, 0x00, 0x01, 0, 0, 0, 0}),
       protocol::ErrorCode::kProtocolError,
       "frame at byte 0 attribute 'length': body length 16777217 bytes exceeds the maximum of 16777216"},
      {"frame version", sends_raw({'S', 'T', 'R', 'D', 7, 0, 5, 0, 4, 0, 0, 0, 0, 0, 0, 0}),
       protocol::ErrorCode::kProtocolError,
       "frame at byte 0 attribute 'version': unsupported protocol version 7 (supported: 1 to 2)"},
      {"hello version", [](FakeClient& c) { c.send(protocol::Hello{{3, 4}, "future", 1, "b"}); },
       protocol::ErrorCode::kUnsupportedVersion, "no common protocol version: client supports 3, 4; server supports 2"},
      // Version 1's results had no cost of transport: its clients are refused.
      {"old client", [](FakeClient& c) { c.send(protocol::Hello{{1}, "old", 1, "b"}); },
       protocol::ErrorCode::kUnsupportedVersion, "no common protocol version: client supports 1; server supports 2"},
      {"before auth", [](FakeClient& c) { c.send(protocol::WorkRequest{4}); }, protocol::ErrorCode::kUnauthenticated,
       "WorkRequest before authentication"},
      {"result before auth",
       [](FakeClient& c) {
         c.send(protocol::Hello{{protocol::kProtocolVersion}, "early", 1, "b"});
         (void)c.receive();
         c.version = protocol::kProtocolVersion;  // framed as the Challenge said
         c.send(protocol::ResultBatch{1, std::string(64, 'a'), {protocol::ResultItem{}}});
       },
       protocol::ErrorCode::kUnauthenticated, "ResultBatch before authentication"},
      {"unknown model",
       [](FakeClient& c) {
         (void)c.handshake("", "asker");
         c.send(protocol::ModelRequest{std::string(64, 'b')});
       },
       protocol::ErrorCode::kUnknownModel, "unknown model " + std::string(64, 'b')},
      {"server message",
       [](FakeClient& c) {
         (void)c.handshake("", "confused");
         c.send(protocol::NoWork{5});
       },
       protocol::ErrorCode::kProtocolError, "NoWork is a server message; a client must not send it"},
  };
  for (const auto& bad : cases) {
    SCOPED_TRACE(bad.name);
    FakeClient c(server.port);
    bad.script(c);
    auto error = c.receive_as<protocol::Error>();
    ASSERT_TRUE(error.has_value()) << c.last_unexpected;
    EXPECT_EQ(error->code, bad.code);
    EXPECT_EQ(error->text, bad.text);
    EXPECT_TRUE(c.closed_by_server());
    EXPECT_TRUE(eventually([&] { return server.log.contains(": " + bad.text); })) << server.log.all();
    expect_served(server.port);
  }
}

// A ResultBatch whose first fitness is patched to `value` after encoding
// (the encoder's precondition forbids non-finite values).
std::vector<std::uint8_t> batch_with_fitness(const protocol::ResultBatch& batch, double value) {
  std::vector<std::uint8_t> frame;
  protocol::encode_frame(batch, frame);
  const std::size_t at = protocol::kHeaderBytes + 8 + 32 + 4 + 8 + 1;  // lease, hash, count, id, status
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, 8);
  for (int b = 0; b < 8; ++b) frame[at + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(bits >> (8 * b));
  const std::uint32_t crc =
      protocol::crc32c(std::span<const std::uint8_t>(frame.data() + protocol::kHeaderBytes, frame.size() - protocol::kHeaderBytes));
  for (int b = 0; b < 4; ++b) frame[12 + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(crc >> (8 * b));
  return frame;
}

TEST(ServerBadInput, BadResultsAreRejectedAndTheClientKeepsItsConnection) {
  Fixture f;
  InProcessServer server(f.path);
  FakeClient c(server.port);
  ASSERT_TRUE(c.handshake("", "sloppy")->ok);
  auto lease = c.lease(3);
  ASSERT_TRUE(lease.has_value());
  ASSERT_EQ(lease->items.size(), 3u);
  const std::string L = std::to_string(lease->lease_id);
  const auto good = FakeClient::evaluate(*lease);

  auto expect_reject = [&](const protocol::ResultBatch& b, const std::string& reason) {
    c.send(b);
    auto r = c.receive_as<protocol::ResultReject>();
    ASSERT_TRUE(r.has_value()) << c.last_unexpected;
    EXPECT_EQ(r->reason, reason);
    EXPECT_TRUE(eventually([&] { return server.log.contains("rejected: " + reason); }));
  };
  auto b = good;
  b.lease_id = lease->lease_id + 1000;
  expect_reject(b, "unknown lease " + std::to_string(lease->lease_id + 1000));
  b = good;
  b.items[1].individual_id += 7;
  expect_reject(b, "individual " + std::to_string(good.items[1].individual_id + 7) + " is not part of lease " + L);
  b = good;
  b.model_hash = std::string(64, 'c');
  expect_reject(b, "model hash " + std::string(64, 'c') + " does not match the model of lease " + L + " (" +
                       lease->model_hash + ")");
  b = good;
  b.items.push_back(b.items[0]);
  expect_reject(b, "ResultBatch has 4 results but lease " + L + " holds 3 genome(s)");
  b = good;
  b.items[2] = b.items[0];
  expect_reject(b, "individual " + std::to_string(good.items[0].individual_id) + " appears twice in the ResultBatch for lease " + L);

  // The good batch is still accepted after all that, in two parts.
  protocol::ResultBatch part = good;
  part.items.resize(1);
  c.send(part);
  auto ack = c.receive_as<protocol::ResultAck>();
  ASSERT_TRUE(ack.has_value()) << c.last_unexpected;
  EXPECT_EQ(ack->individual_ids, std::vector<std::uint64_t>{good.items[0].individual_id});
  c.send(good);  // includes the first again: a duplicate, acknowledged again
  ack = c.receive_as<protocol::ResultAck>();
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->individual_ids.size(), 3u);

  // NaN and infinity are refused at decode: Error and close.
  auto lease2 = c.lease(1);
  ASSERT_TRUE(lease2.has_value());
  const auto nan_batch = FakeClient::evaluate(*lease2);
  c.send_raw(batch_with_fitness(nan_batch, std::numeric_limits<double>::quiet_NaN()));
  auto error = c.receive_as<protocol::Error>();
  ASSERT_TRUE(error.has_value()) << c.last_unexpected;
  const std::string id = std::to_string(nan_batch.items[0].individual_id);
  EXPECT_EQ(error->text, "ResultBatch attribute 'items[0].fitness': fitness of individual " + id + " is NaN");
  EXPECT_TRUE(c.closed_by_server());

  FakeClient d(server.port);
  ASSERT_TRUE(d.handshake("", "sloppy-2")->ok);
  auto lease3 = d.lease(1);
  ASSERT_TRUE(lease3.has_value());
  d.send_raw(batch_with_fitness(FakeClient::evaluate(*lease3), std::numeric_limits<double>::infinity()));
  error = d.receive_as<protocol::Error>();
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->text, "ResultBatch attribute 'items[0].fitness': fitness of individual " +
                             std::to_string(lease3->items[0].individual_id) + " is +infinity");
  expect_served(server.port);
}

}  // namespace
}  // namespace strider::server
