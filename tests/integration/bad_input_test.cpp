// Bad input against a running strider-server process, through a raw TCP
// socket on 127.0.0.1: each gets its exact error text (in the reply and in
// the server's log, which names the peer), and afterwards a well-behaved
// strider-client still finishes the run with the in-process GA's result.
#include <fstream>
#include <iterator>

#include "common/core/sha256.hpp"
#include "tests/integration/integration_fixture.hpp"
#include "tests/integration/wire_client.hpp"

namespace strider::integration {
namespace {

const std::string kToken = "integration-test-token-0123456789";

class BadInput : public IntegrationTest {
 protected:
  void SetUp() override {
    IntegrationTest::SetUp();
    token_file_ = path("token");
    std::ofstream(token_file_) << kToken << "\n";
    db_ = path("run.db");
    run_ = create_sphere_run(db_, 20, 4, 3);
    // Short leases: a lease the bad peer holds goes back to the queue soon.
    server_ = start_server(db_, "127.0.0.1:0", {"--token-file", token_file_, "--lease-seconds", "2", "--verification-seconds", "1"});
  }

  // The server's log has `text` for the peer on `port` (within 5 s).
  void expect_logged(unsigned short port, const std::string& text) {
    const std::string line = "strider-server: 127.0.0.1:" + std::to_string(port) + ": " + text;
    EXPECT_TRUE(wait_until([&] { return server_.process->output().find(line) != std::string::npos; }, seconds(5)))
        << "not in the server log: " << line << "\n" << tail(server_.process->output(), 2000);
  }

  // `c` is answered Error(code, text) and closed, and the server logs the
  // text for its port.
  void expect_error_and_close(WireClient& c, protocol::ErrorCode code, const std::string& text) {
    auto e = c.receive_as<protocol::Error>();
    ASSERT_TRUE(e) << c.last;
    EXPECT_EQ(e->code, code);
    EXPECT_EQ(e->text, text);
    EXPECT_TRUE(c.closed_by_server());
    expect_logged(c.local_port(), text);
  }

  // `c` sends `b` and is answered ResultReject(`reason`), still connected.
  void expect_rejected(WireClient& c, const protocol::ResultBatch& b, const std::string& reason) {
    c.send(b);
    auto rej = c.receive_as<protocol::ResultReject>();
    ASSERT_TRUE(rej) << c.last;
    EXPECT_EQ(rej->reason, reason);
  }

  // An authenticated peer.
  std::unique_ptr<WireClient> peer(const std::string& id) {
    auto c = std::make_unique<WireClient>(server_.port);
    EXPECT_TRUE(c->connected());
    auto auth = c->handshake(kToken, id);
    EXPECT_TRUE(auth && auth->ok) << c->last;
    return c;
  }

  // A well-behaved client finishes the run; the result is the reference's.
  void expect_good_client_finishes() {
    ASSERT_TRUE(server_.process && server_.process->running()) << server_.process->output();
    start_client(server_.address, "good", {"--token-file", token_file_});
    ASSERT_TRUE(wait_for_state(db_, run_, store::RunState::done, seconds(60), {server_.process}));
    expect_same_run(stored_history(db_, run_), reference_for(db_, run_));
  }

  // Closes `c` first: a connected peer that never asks for work would hold
  // up verification.
  void close_then_good_client_finishes(std::unique_ptr<WireClient>& c) {
    c.reset();
    expect_good_client_finishes();
  }

  std::string token_file_, db_;
  std::int64_t run_ = 0;
  ServerProcess server_;
};

TEST_F(BadInput, GarbageBytesGetProtocolErrorAndClose) {
  WireClient c(server_.port);
  ASSERT_TRUE(c.connected());
  c.send_raw(std::string("GET / HTTP/1.1\r\nHost: x\r\n\r\n"));
  ASSERT_NO_FATAL_FAILURE(expect_error_and_close(
      c, protocol::ErrorCode::kProtocolError, "frame at byte 0 attribute 'magic': bad magic: expected 'STRD' got 'GET '"));
  // Binary garbage (a TLS ClientHello) is named by its bytes.
  WireClient t(server_.port);
  t.send_raw(std::vector<std::uint8_t>{0x16, 0x03, 0x01, 0x00, 0xa5, 0x01, 0x00, 0x00});
  auto e2 = t.receive_as<protocol::Error>();
  ASSERT_TRUE(e2) << t.last;
  EXPECT_EQ(e2->text, "frame at byte 0 attribute 'magic': bad magic: expected 'STRD' got bytes 16 03 01 00");
  EXPECT_TRUE(t.closed_by_server());
  expect_good_client_finishes();
}

TEST_F(BadInput, OversizedLengthIsRefusedBeforeAnyBody) {
  WireClient c(server_.port);
  ASSERT_TRUE(c.connected());
  c.send_raw(raw_header(1, 1, 16777217));
  ASSERT_NO_FATAL_FAILURE(expect_error_and_close(
      c, protocol::ErrorCode::kProtocolError,
      "frame at byte 0 attribute 'length': body length 16777217 bytes exceeds the maximum of 16777216"));
  expect_good_client_finishes();
}

TEST_F(BadInput, WrongVersionInHeaderAndInHello) {
  WireClient c(server_.port);
  c.send_raw(raw_header(7, 1, 0));
  ASSERT_NO_FATAL_FAILURE(expect_error_and_close(
      c, protocol::ErrorCode::kProtocolError,
      "frame at byte 0 attribute 'version': unsupported protocol version 7 (supported: 1 to 2)"));

  // A well-framed Hello whose versions the server does not speak.
  WireClient h(server_.port);
  h.send(protocol::Hello{{3, 4}, "future-client", 1, "a future build"});
  ASSERT_NO_FATAL_FAILURE(expect_error_and_close(h, protocol::ErrorCode::kUnsupportedVersion,
                                                 "no common protocol version: client supports 3, 4; server supports 2"));
  expect_good_client_finishes();
}

TEST_F(BadInput, WrongTokenIsRefusedAndTheClientExits3) {
  WireClient c(server_.port);
  auto auth = c.handshake("not-the-token-but-long-enough", "intruder");
  ASSERT_TRUE(auth) << c.last;
  EXPECT_FALSE(auth->ok);
  const std::string reason = "authentication failed: wrong token for client 'intruder'";
  EXPECT_EQ(auth->reason, reason);
  EXPECT_TRUE(c.closed_by_server());
  expect_logged(c.local_port(), "handshake refused: " + reason);

  // Work before authentication: Error(3).
  WireClient w(server_.port);
  w.send(protocol::WorkRequest{4});
  auto e = w.receive_as<protocol::Error>();
  ASSERT_TRUE(e) << w.last;
  EXPECT_EQ(e->code, protocol::ErrorCode::kUnauthenticated);
  EXPECT_EQ(e->text, "WorkRequest before authentication");
  EXPECT_TRUE(w.closed_by_server());

  // The real client with a wrong token: exit status 3 and the reason.
  const std::string wrong = path("wrong-token");
  std::ofstream(wrong) << "not-the-token-but-long-enough\n";
  ChildProcess* intruder = start_client(server_.address, "intruder-2", {"--token-file", wrong});
  ASSERT_NE(intruder, nullptr);
  ASSERT_TRUE(intruder->wait_for(seconds(20))) << intruder->output();
  EXPECT_EQ(intruder->exit_code(), std::optional<int>(3)) << intruder->describe_exit();
  EXPECT_NE(intruder->output().find("strider-client: the server refused the token: authentication failed: wrong "
                                    "token for client 'intruder-2'"),
            std::string::npos)
      << intruder->output();
  expect_good_client_finishes();
}

TEST_F(BadInput, NanFitnessClosesTheConnection) {
  auto c = peer("nan-sender");
  auto lease = c->lease(2);
  ASSERT_TRUE(lease) << c->last;
  protocol::ResultBatch b{lease->lease_id, lease->model_hash, {}};
  protocol::ResultItem r;
  r.individual_id = lease->items[0].individual_id;
  r.fitness = std::nan("");
  b.items.push_back(r);
  c->send(b);
  ASSERT_NO_FATAL_FAILURE(expect_error_and_close(*c, protocol::ErrorCode::kProtocolError,
                                                 "ResultBatch attribute 'items[0].fitness': fitness of individual " +
                                                     std::to_string(r.individual_id) + " is NaN"));
  expect_good_client_finishes();
}

TEST_F(BadInput, UnknownLeaseIsRejectedAndTheConnectionKept) {
  auto c = peer("stale");
  const std::uint64_t bogus = (static_cast<std::uint64_t>(run_) << 40) | 123456;
  protocol::ResultBatch b{bogus, sha256_hex("objective:sphere"), {}};
  protocol::ResultItem r;
  r.individual_id = static_cast<std::uint64_t>(run_) << 40;
  r.fitness = -1.0;
  b.items.push_back(r);
  c->send(b);
  auto rej = c->receive_as<protocol::ResultReject>();
  ASSERT_TRUE(rej) << c->last;
  EXPECT_EQ(rej->lease_id, bogus);
  EXPECT_EQ(rej->reason, "unknown lease " + std::to_string(bogus));
  expect_logged(c->local_port(), "ResultBatch for lease " + std::to_string(bogus) + " rejected: unknown lease " +
                                     std::to_string(bogus));
  // Still connected and served.
  EXPECT_TRUE(c->lease(1)) << c->last;
  close_then_good_client_finishes(c);  // why it closes first: the DISABLED test below
}

TEST_F(BadInput, WrongModelHashIsRejected) {
  auto c = peer("wrong-model");
  auto lease = c->lease(2);
  ASSERT_TRUE(lease) << c->last;
  const std::string wrong = sha256_hex("objective:rastrigin");
  protocol::ResultBatch b{lease->lease_id, wrong, {}};
  protocol::ResultItem r;
  r.individual_id = lease->items[0].individual_id;
  r.fitness = -1.0;
  b.items.push_back(r);
  ASSERT_NO_FATAL_FAILURE(expect_rejected(*c, b,
                                          "model hash " + wrong + " does not match the model of lease " +
                                              std::to_string(lease->lease_id) + " (" + lease->model_hash + ")"));
  close_then_good_client_finishes(c);
}

TEST_F(BadInput, ResultsOfTheWrongLengthAreRejected) {
  auto c = peer("miscounter");
  auto lease = c->lease(2);
  ASSERT_TRUE(lease) << c->last;
  const std::string L = std::to_string(lease->lease_id);
  protocol::ResultItem r;
  r.fitness = -1.0;
  // More results than the lease holds.
  protocol::ResultBatch more{lease->lease_id, lease->model_hash, {}};
  for (std::size_t k = 0; k <= lease->items.size(); ++k) {
    r.individual_id = lease->items[0].individual_id + k;
    more.items.push_back(r);
  }
  ASSERT_NO_FATAL_FAILURE(expect_rejected(*c, more,
                                          "ResultBatch has " + std::to_string(more.items.size()) + " results but lease " +
                                              L + " holds " + std::to_string(lease->items.size()) + " genome(s)"));
  // An individual the lease does not hold.
  protocol::ResultBatch foreign{lease->lease_id, lease->model_hash, {}};
  r.individual_id = lease->items.back().individual_id + 1000;
  foreign.items.push_back(r);
  ASSERT_NO_FATAL_FAILURE(
      expect_rejected(*c, foreign, "individual " + std::to_string(r.individual_id) + " is not part of lease " + L));
  // The same individual twice.
  protocol::ResultBatch twice{lease->lease_id, lease->model_hash, {}};
  r.individual_id = lease->items[0].individual_id;
  twice.items = {r, r};
  ASSERT_NO_FATAL_FAILURE(expect_rejected(
      *c, twice, "individual " + std::to_string(r.individual_id) + " appears twice in the ResultBatch for lease " + L));
  close_then_good_client_finishes(c);
}

TEST_F(BadInput, ErrorItemForAWrongLengthGenomeIsAcknowledgedButNotRecorded) {
  auto c = peer("short-genome");
  auto lease = c->lease(1);
  ASSERT_TRUE(lease) << c->last;
  ASSERT_EQ(lease->items.size(), 1u);
  const auto id = lease->items[0].individual_id;
  protocol::ResultItem r;
  r.individual_id = id;
  r.status = protocol::EvaluationStatus::kError;
  r.error_text = "genome of individual " + std::to_string(id) + " has 60 genes; model 'sphere' needs 61";
  c->send(protocol::ResultBatch{lease->lease_id, lease->model_hash, {r}});
  auto ack = c->receive_as<protocol::ResultAck>();
  ASSERT_TRUE(ack) << c->last;
  EXPECT_EQ(ack->individual_ids, std::vector<std::uint64_t>{id});
  // Not recorded: the individual has no fitness yet.
  const auto s = status(db_, run_);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->evaluations, 0);
  close_then_good_client_finishes(c);  // the genome went out again and the result is the reference's
}

// A verification waiting for a silent connected peer goes on as soon as the
// peer leaves.
TEST_F(BadInput, SilentPeerLeavingReleasesTheVerificationWait) {
  auto c = peer("silent");
  ASSERT_TRUE(server_.process->running());
  start_client(server_.address, "good", {"--token-file", token_file_});
  ASSERT_TRUE(wait_until(
      [&] {
        auto s = status(db_, run_);
        return s && s->generation_evaluated == s->population;
      },
      seconds(20), {server_.process}));
  std::this_thread::sleep_for(milliseconds(500));
  c.reset();
  ASSERT_TRUE(wait_for_state(db_, run_, store::RunState::done, seconds(60), {server_.process}));
  expect_same_run(stored_history(db_, run_), reference_for(db_, run_));
}

// A client that stays connected but never asks for work (hung, or busy for
// long) must not hold up the generation's verification: the server gives up
// on it after --verification-seconds and leaves that best unverified.
TEST_F(BadInput, ConnectedPeerThatNeverAsksForWorkDoesNotStallTheRun) {
  auto c = peer("silent");
  expect_good_client_finishes();
}

// A physically absurd model (1e-30 kg trunk, which aborts ODE) never reaches a client
// through a real server: run create refuses it with the loader's limit,
// and the running server's own run still finishes.
TEST_F(BadInput, PhysicallyAbsurdModelIsRefusedWhenTheRunIsCreated) {
  std::ifstream in(kModelsDir + "/test-biped.xml", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "mass_kg=\"50.7144\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "mass_kg=\"1e-30\"");
  const std::string bad = path("feather.xml");
  std::ofstream(bad, std::ios::binary) << text;
  const auto r = strider({"run", "create", "--db", db_, "--model", bad, "--population", "10", "--generations", "2",
                           "--seed", "1"});
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("feather.xml:56: segment 'trunk' attribute 'mass_kg': implausible: the segment's share of "
                       "the total mass is"),
            std::string::npos)
      << r.err;
  expect_good_client_finishes();
}

}  // namespace
}  // namespace strider::integration
