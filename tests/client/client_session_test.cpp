// The client against a scripted fake server on 127.0.0.1: handshake,
// leases, model fetch, heartbeats, acknowledgements, resends, rejects.
#include <gtest/gtest.h>

#include <bit>
#include <functional>
#include <map>
#include <optional>

#include "client/build_fingerprint.hpp"
#include "client/client.hpp"
#include "common/protocol/auth.hpp"
#include "common/sim/evaluation.hpp"
#include "tests/client/fake_server.hpp"
#include "tests/client/running_client.hpp"
#include "tests/client/session_script.hpp"
#include "tests/client/test_models.hpp"

namespace strider::client {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // strider::client::testing
using protocol::EvaluationStatus;
using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

const std::string kSimText = short_biped_text();
const std::string kSimHash = sha256_hex(kSimText);
const std::string kSphereText = "objective:sphere";
const std::string kSphereHash = sha256_hex(kSphereText);

ClientOptions options_for(const FakeServer& server) {
  ClientOptions o;
  o.server = Endpoint{"127.0.0.1", std::to_string(server.port())};
  o.threads = 2;
  o.batch = 1;
  o.client_id = "test-client";
  o.backoff_initial = 20ms;
  o.backoff_max = 100ms;
  o.connect_timeout = 5s;
  o.handshake_timeout = 5s;
  return o;
}

std::vector<protocol::LeaseItem> sphere_items(std::uint64_t first_id, std::size_t n) {
  std::vector<protocol::LeaseItem> items;
  for (std::size_t i = 0; i < n; ++i) items.push_back({first_id + i, random_synthetic_genome(first_id + i)});
  return items;
}

double sphere(const std::vector<double>& genome) {
  return opt::SyntheticObjective::by_name("sphere").value().fitness(genome);
}

// Acks every batch and serves the sphere objective, as most tests need.
Answers serving_sphere() {
  Answers a;
  a.models = {{kSphereHash, kSphereText}};
  return a;
}

// Each test runs one client against the fake server and scripts the
// server's side; `seen` and `answers` serve the current connection unless a
// test keeps its own.
class ClientSession : public ::testing::Test {
 protected:
  // Starts the client with the test options as `adjust` changes them.
  void start(const std::function<void(ClientOptions&)>& adjust = {}) {
    options = options_for(server);
    if (adjust) adjust(options);
    client.emplace(options);
  }
  // The client's next connection, handshake done.
  AssertionResult connect() { return accept_handshaken(server, peer); }
  // connect(), then serves until the client's first WorkRequest.
  AssertionResult connect_until_request() {
    if (auto ok = connect(); !ok) return ok;
    return serve_until([&] { return !seen.work_requests.empty(); });
  }
  // pump() with `seen` and `answers`; the failure says what the peer saw.
  AssertionResult serve_until(const std::function<bool()>& done) { return serve_until(seen, answers, done); }
  AssertionResult serve_until(Observed& into, const Answers& with, const std::function<bool()>& done) {
    if (pump(*peer, into, with, done)) return AssertionSuccess();
    return AssertionFailure() << peer->error();
  }

  FakeServer server;
  ClientOptions options;
  std::optional<RunningClient> client;
  std::unique_ptr<FakePeer> peer;
  Observed seen;
  Answers answers = serving_sphere();
};

TEST_F(ClientSession, HandshakeWithTokenSendsHelloAndAValidMac) {
  start([](ClientOptions& o) { o.token = "0123456789abcdef-shared"; });
  peer = server.accept();
  ASSERT_TRUE(peer);
  auto hs = peer->handshake(options.token);
  ASSERT_TRUE(hs) << peer->error();
  EXPECT_TRUE(hs->mac_ok);
  EXPECT_EQ(hs->hello.supported_versions, (std::vector<std::uint16_t>{protocol::kProtocolVersion}));
  EXPECT_EQ(hs->hello.client_id, "test-client");
  EXPECT_EQ(hs->hello.thread_count, 2u);
  EXPECT_EQ(hs->hello.build_fingerprint, build_fingerprint());
  auto request = peer->expect<protocol::WorkRequest>();
  ASSERT_TRUE(request) << peer->error();
  EXPECT_EQ(request->max_genomes, 2u);  // threads x batch
  peer->send(protocol::NoWork{60000});
  client->client().request_stop();
  EXPECT_TRUE(peer->expect<protocol::Goodbye>()) << peer->error();
  peer->close();
  ASSERT_TRUE(client->wait());
  EXPECT_EQ(client->exit_code(), kExitOk);
  EXPECT_EQ(client->client().stats().sessions, 1u);
}

TEST_F(ClientSession, HandshakeWithoutTokenUsesTheEmptyKey) {
  start();
  peer = server.accept();
  ASSERT_TRUE(peer);
  auto hs = peer->handshake("");
  ASSERT_TRUE(hs) << peer->error();
  EXPECT_EQ(hs->response.mac,
            protocol::compute_auth_mac("", hs->server_nonce, hs->response.client_nonce, "test-client"));
  EXPECT_TRUE(peer->expect<protocol::WorkRequest>()) << peer->error();
}

TEST_F(ClientSession, RefusedTokenIsFinal) {
  start([](ClientOptions& o) { o.token = "0123456789abcdef-wrong"; });
  peer = server.accept();
  ASSERT_TRUE(peer);
  auto hs = peer->handshake("0123456789abcdef-right");
  ASSERT_TRUE(hs) << peer->error();
  EXPECT_FALSE(hs->accepted);
  ASSERT_TRUE(client->wait());
  EXPECT_EQ(client->exit_code(), kExitRefused);
  EXPECT_EQ(client->client().failure(), "the server refused the token: wrong token");
  EXPECT_TRUE(client->logged("the server refused the token: wrong token"));
  EXPECT_EQ(client->client().stats().connect_attempts, 1u);
}

TEST_F(ClientSession, EvaluatesBitForBitAndFetchesEachModelOnce) {
  start([](ClientOptions& o) { o.batch = 2; });
  answers.models[kSimHash] = kSimText;
  ASSERT_TRUE(connect());
  ASSERT_TRUE(serve_until([&] { return seen.work_requests.size() == 1; }));
  EXPECT_EQ(seen.work_requests[0].max_genomes, 4u);

  std::map<std::uint64_t, std::vector<double>> genomes;
  std::vector<protocol::LeaseItem> items;
  for (std::uint64_t id = 1; id <= 3; ++id) {
    genomes[id] = random_biped_genome(id);
    items.push_back({id, genomes[id]});
  }
  peer->send(lease(11, kSimHash, items));
  ASSERT_TRUE(serve_until([&] { return seen.results.size() == 3; }));
  for (std::uint64_t id = 4; id <= 5; ++id) genomes[id] = random_biped_genome(id);
  peer->send(lease(12, kSimHash, {{4, genomes[4]}, {5, genomes[5]}}));
  ASSERT_TRUE(serve_until([&] { return seen.results.size() == 5; }));
  ASSERT_EQ(seen.model_requests.size(), 1u);
  EXPECT_EQ(seen.model_requests[0].model_hash, kSimHash);
  for (const auto& [id, genome] : genomes) {
    const auto expected = sim::evaluate(short_biped(), genome).value();
    const protocol::ResultItem& r = seen.results.at(id);
    EXPECT_EQ(r.status, EvaluationStatus::kOk) << r.error_text;
    EXPECT_EQ(bits(r.fitness), bits(expected.fitness)) << "individual " << id;
    EXPECT_EQ(bits(r.speed_m_s), bits(expected.speed_m_s)) << "individual " << id;
    EXPECT_EQ(bits(r.metabolic_energy_j), bits(expected.metabolic_energy_j)) << "individual " << id;
    EXPECT_EQ(r.fell, expected.fell);
  }
  for (const auto& b : seen.batches) EXPECT_EQ(b.model_hash, kSimHash);

  // A synthetic objective travels like a model.
  peer->send(lease(13, kSphereHash, sphere_items(20, 3)));
  ASSERT_TRUE(serve_until([&] { return seen.results.size() == 8; }));
  ASSERT_EQ(seen.model_requests.size(), 2u);
  for (std::uint64_t id = 20; id < 23; ++id)
    EXPECT_EQ(bits(seen.results.at(id).fitness), bits(sphere(random_synthetic_genome(id))));

  // The cache outlives the connection.
  peer->close();
  Observed again;
  ASSERT_TRUE(connect());
  ASSERT_TRUE(serve_until(again, answers, [&] { return !again.work_requests.empty(); }));
  peer->send(lease(14, kSimHash, {{30, random_biped_genome(30)}}));
  ASSERT_TRUE(serve_until(again, answers, [&] { return again.results.count(30) == 1; }));
  EXPECT_TRUE(again.model_requests.empty());
  EXPECT_EQ(again.results.at(30).status, EvaluationStatus::kOk);
  client->client().request_stop();
  ASSERT_TRUE(serve_until(again, answers, [&] { return again.goodbye; }));
  ASSERT_TRUE(client->wait());
  EXPECT_EQ(client->client().stats().model_compilations, 2u);
}

TEST_F(ClientSession, WrongLengthGenomeIsAnErrorItemAndTheRestIsFine) {
  start([](ClientOptions& o) {
    o.max_evaluations = 3;
    o.batch = 2;
  });
  ASSERT_TRUE(connect_until_request());
  EXPECT_EQ(seen.work_requests[0].max_genomes, 3u);  // the --max-evaluations budget
  auto items = sphere_items(1, 3);
  items[1].genome.pop_back();
  peer->send(lease(5, kSphereHash, items));
  ASSERT_TRUE(serve_until([&] { return seen.goodbye; }));
  ASSERT_EQ(seen.results.size(), 3u);
  EXPECT_EQ(seen.results.at(2).status, EvaluationStatus::kError);
  EXPECT_EQ(seen.results.at(2).error_text, "genome of individual 2 has 60 genes; objective 'sphere' needs 61");
  EXPECT_EQ(seen.results.at(2).fitness, 0.0);
  for (std::uint64_t id : {1u, 3u}) {
    EXPECT_EQ(seen.results.at(id).status, EvaluationStatus::kOk);
    EXPECT_EQ(bits(seen.results.at(id).fitness), bits(sphere(random_synthetic_genome(id))));
  }
  ASSERT_TRUE(client->wait());
  EXPECT_EQ(client->exit_code(), kExitOk);
}

TEST_F(ClientSession, UnacknowledgedResultsAreResentAfterAReconnect) {
  start([](ClientOptions& o) { o.max_evaluations = 2; });
  answers.ack = false;
  ASSERT_TRUE(connect_until_request());
  peer->send(lease(8, kSphereHash, sphere_items(1, 2)));
  ASSERT_TRUE(serve_until([&] { return seen.results.size() == 2; }));
  peer->close();  // the server goes away before the results are durable

  ASSERT_TRUE(connect());
  Observed second;
  // Acknowledged now: the client has nothing left and says goodbye.
  ASSERT_TRUE(serve_until(second, Answers{}, [&] { return second.goodbye; }));
  ASSERT_EQ(second.results.size(), 2u);
  for (const auto& [id, r] : seen.results) EXPECT_EQ(second.results.at(id), r);
  EXPECT_EQ(second.batches.front().lease_id, 8u);
  EXPECT_TRUE(second.work_requests.empty());  // the budget was spent
  ASSERT_TRUE(client->wait());
  EXPECT_EQ(client->exit_code(), kExitOk);
  EXPECT_EQ(client->client().stats().results_acknowledged, 2u);
  EXPECT_EQ(client->client().stats().sessions, 2u);
}

TEST_F(ClientSession, UnacknowledgedResultsAreResentOnTheSameConnectionAfterTheTimeout) {
  start([](ClientOptions& o) {
    o.max_evaluations = 1;
    o.resend_after = 100ms;
  });
  answers.ack = false;
  ASSERT_TRUE(connect_until_request());
  peer->send(lease(9, kSphereHash, sphere_items(1, 1)));
  ASSERT_TRUE(serve_until([&] { return seen.batches.size() == 2; }));
  EXPECT_EQ(seen.batches[0], seen.batches[1]);
  ASSERT_TRUE(serve_until(seen, Answers{}, [&] { return seen.goodbye; }));  // acknowledged now
  ASSERT_TRUE(client->wait());
}

TEST_F(ClientSession, ResultRejectDropsTheResults) {
  start([](ClientOptions& o) {
    o.max_evaluations = 2;
    o.resend_after = 100ms;  // a result kept by mistake would come back quickly
  });
  answers.reject = "lease 5 is unknown";
  ASSERT_TRUE(connect_until_request());
  peer->send(lease(5, kSphereHash, sphere_items(1, 2)));
  // Nothing is left to acknowledge, so the client finishes without resending.
  ASSERT_TRUE(serve_until([&] { return seen.goodbye; }));
  std::size_t items = 0;
  for (const auto& b : seen.batches) items += b.items.size();
  EXPECT_EQ(items, 2u);
  ASSERT_TRUE(client->wait());
  EXPECT_EQ(client->exit_code(), kExitOk);
  EXPECT_EQ(client->client().stats().results_rejected, 2u);
  EXPECT_EQ(client->client().stats().results_acknowledged, 0u);
  const auto log = client->log();
  bool found = false;
  for (const auto& l : log) found = found || l.find("the server rejected results of lease 5 (") == 0;
  EXPECT_TRUE(found);
  EXPECT_TRUE(client->logged("the server rejected results of lease 5 (2 dropped): lease 5 is unknown") ||
              client->logged("the server rejected results of lease 5 (1 dropped): lease 5 is unknown"));
}

TEST_F(ClientSession, HeartbeatsArriveWhileEvaluationsAreSlow) {
  start([](ClientOptions& o) {
    o.threads = 1;
    o.max_evaluations = 1;
    o.eval_delay = 400ms;  // test-only: a slow evaluation
  });
  ASSERT_TRUE(connect_until_request());
  peer->send(lease(77, kSphereHash, sphere_items(1, 1), /*deadline_ms=*/200));  // heartbeat every 50 ms
  ASSERT_TRUE(serve_until([&] { return !seen.batches.empty(); }));
  ASSERT_GE(seen.heartbeats.size(), 1u);
  for (const auto& h : seen.heartbeats) EXPECT_EQ(h.lease_ids, (std::vector<std::uint64_t>{77}));
  ASSERT_TRUE(serve_until([&] { return seen.goodbye; }));
  ASSERT_TRUE(client->wait());
}

TEST_F(ClientSession, AsksForTheNextLeaseBeforeTheFirstRunsDryButHoldsAtMostTwo) {
  start([](ClientOptions& o) {
    o.threads = 2;
    o.batch = 2;
    o.eval_delay = 150ms;
    o.max_evaluations = 12;
  });
  ASSERT_TRUE(connect());
  ASSERT_TRUE(serve_until([&] { return seen.work_requests.size() == 1; }));
  EXPECT_EQ(seen.work_requests[0].max_genomes, 4u);
  peer->send(lease(1, kSphereHash, sphere_items(100, 4)));
  // Asked again at once: one batch per thread is all that is queued.
  ASSERT_TRUE(serve_until([&] { return seen.work_requests.size() == 2; }));
  EXPECT_EQ(seen.results_at_request[1], 0u);
  EXPECT_EQ(seen.work_requests[1].max_genomes, 4u);
  peer->send(lease(2, kSphereHash, sphere_items(200, 4)));
  // Now 8 = 2 x threads x batch are held: the next request waits until
  // the first lease is done.
  ASSERT_TRUE(serve_until([&] { return seen.work_requests.size() == 3; }));
  EXPECT_EQ(seen.results_at_request[2], 4u);
  EXPECT_EQ(seen.work_requests[2].max_genomes, 4u);
  peer->send(protocol::NoWork{10});
  client->client().request_stop();
  ASSERT_TRUE(serve_until([&] { return seen.goodbye; }));
  ASSERT_TRUE(client->wait());
}

TEST_F(ClientSession, ReconnectsWithBackOffWhileTheServerIsAway) {
  start();
  for (int i = 0; i < 3; ++i) {
    peer = server.accept();
    ASSERT_TRUE(peer);
    peer->close();  // accepted, then gone before the handshake
  }
  ASSERT_TRUE(connect());
  EXPECT_TRUE(peer->expect<protocol::WorkRequest>()) << peer->error();
  EXPECT_EQ(client->client().stats().connect_attempts, 4u);
  bool logged = false;
  for (const auto& l : client->log())
    logged = logged || l.find("cannot reach 127.0.0.1:" + std::to_string(server.port()) + " (attempt 3): ") == 0;
  EXPECT_TRUE(logged);
}

TEST_F(ClientSession, UnknownModelTurnsTheLeaseIntoErrorItems) {
  start([](ClientOptions& o) { o.max_evaluations = 1; });
  ASSERT_TRUE(connect());
  ASSERT_TRUE(peer->expect<protocol::WorkRequest>()) << peer->error();
  const std::string hash(64, 'c');
  peer->send(lease(3, hash, sphere_items(1, 1)));
  auto request = peer->expect<protocol::ModelRequest>();
  ASSERT_TRUE(request) << peer->error();
  EXPECT_EQ(request->model_hash, hash);
  peer->send(protocol::Error{protocol::ErrorCode::kUnknownModel, "no model " + hash});
  peer->close();
  ASSERT_TRUE(connect());
  ASSERT_TRUE(serve_until(seen, Answers{}, [&] { return seen.goodbye; }));
  ASSERT_EQ(seen.results.size(), 1u);
  EXPECT_EQ(seen.results.at(1).status, EvaluationStatus::kError);
  EXPECT_EQ(seen.results.at(1).error_text, "the server has no model " + hash + ": no model " + hash);
  ASSERT_TRUE(client->wait());
}

}  // namespace
}  // namespace strider::client
