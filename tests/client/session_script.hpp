#pragma once
// The fake server's side of a scripted session: what it has seen of the
// client, how it answers by itself (acks, models), and a bounded loop that
// handles messages until a condition holds. Shared by the session and
// process tests.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tests/client/fake_server.hpp"

namespace strider::client::testing {

// What the fake server has seen, and how it answers on its own.
struct Observed {
  std::vector<protocol::WorkRequest> work_requests;
  std::vector<protocol::ModelRequest> model_requests;
  std::vector<protocol::ResultBatch> batches;
  std::map<std::uint64_t, protocol::ResultItem> results;  // by individual id
  std::vector<protocol::Heartbeat> heartbeats;
  bool goodbye = false;
  // Results received when each WorkRequest arrived.
  std::vector<std::size_t> results_at_request;
};

struct Answers {
  bool ack = true;                       // ResultAck every batch
  std::string reject;                    // non-empty: ResultReject every batch instead
  std::map<std::string, std::string> models;  // hash -> text for ModelRequest
};

// Handles the client's messages until `done` holds; false on timeout or close.
inline bool pump(FakePeer& peer, Observed& seen, const Answers& answers, const std::function<bool()>& done,
          std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    auto m = peer.read(left);
    if (!m) return false;
    if (auto* w = std::get_if<protocol::WorkRequest>(&*m)) {
      seen.work_requests.push_back(*w);
      seen.results_at_request.push_back(seen.results.size());
    } else if (auto* r = std::get_if<protocol::ModelRequest>(&*m)) {
      seen.model_requests.push_back(*r);
      const auto it = answers.models.find(r->model_hash);
      if (it != answers.models.end()) peer.send(protocol::ModelData{it->first, it->second});
    } else if (auto* b = std::get_if<protocol::ResultBatch>(&*m)) {
      seen.batches.push_back(*b);
      std::vector<std::uint64_t> ids;
      for (const auto& item : b->items) {
        seen.results[item.individual_id] = item;
        ids.push_back(item.individual_id);
      }
      if (!answers.reject.empty())
        peer.send(protocol::ResultReject{b->lease_id, answers.reject});
      else if (answers.ack)
        peer.send(protocol::ResultAck{b->lease_id, ids});
    } else if (auto* h = std::get_if<protocol::Heartbeat>(&*m)) {
      seen.heartbeats.push_back(*h);
    } else if (std::holds_alternative<protocol::Goodbye>(*m)) {
      seen.goodbye = true;
      peer.close();  // as a server does: the client drains until this close
    } else {
      ADD_FAILURE() << "unexpected " << protocol::message_type_name(protocol::message_type(*m));
    }
  }
  return true;
}

// The client's next connection into `peer`, with the handshake done; the
// failure says which step failed.
inline ::testing::AssertionResult accept_handshaken(FakeServer& server, std::unique_ptr<FakePeer>& peer) {
  peer = server.accept();
  if (!peer) return ::testing::AssertionFailure() << "the client did not connect";
  if (!peer->handshake()) return ::testing::AssertionFailure() << "handshake: " << peer->error();
  return ::testing::AssertionSuccess();
}

inline protocol::WorkLease lease(std::uint64_t id, const std::string& hash, std::vector<protocol::LeaseItem> items,
                          std::uint32_t deadline_ms = 60000) {
  return protocol::WorkLease{id, deadline_ms, hash, std::move(items)};
}

}  // namespace strider::client::testing
