#pragma once
// Every evaluated result the server has not yet acknowledged as durable
// (docs/protocol.md "Work, leases and acknowledgements", step 7). A result
// leaves only by ResultAck (durable) or ResultReject (never accepted); it is
// resent after `resend_after` on the same connection and after every
// reconnect. Pure bookkeeping with explicit time; single-threaded.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "common/protocol/messages.hpp"

namespace strider::client {

class ResultBuffer {
 public:
  using Clock = std::chrono::steady_clock;

  // Keeps a result of lease `lease_id` on model `model_hash`. A second
  // result for the same (lease, individual) replaces the first.
  void add(std::uint64_t lease_id, const std::string& model_hash, protocol::ResultItem item);

  // The results due for sending at `now`: never sent on this connection, or
  // sent at least `resend_after` ago. Grouped by lease into batches of at
  // most max_items (1..kMaxLeaseItems), in lease then individual order;
  // each is marked sent at `now`.
  std::vector<protocol::ResultBatch> take_due(Clock::time_point now, Clock::duration resend_after,
                                              std::size_t max_items);
  // When the earliest sent, unacknowledged result falls due for resending
  // (time_point::max() when none is in flight).
  Clock::time_point next_resend(Clock::duration resend_after) const;
  // True when some result has never been sent on this connection.
  bool has_unsent() const;

  // A new connection: everything is due again.
  void mark_all_unsent();

  // ResultAck: forgets the named results of the lease; unknown ids are
  // ignored (a duplicate ack). Returns how many were forgotten.
  std::size_t acknowledge(std::uint64_t lease_id, std::span<const std::uint64_t> individual_ids);

  // ResultReject: forgets the lease's results that were sent (the rejected
  // batches); results not yet sent stay. Returns how many were dropped.
  std::size_t reject(std::uint64_t lease_id);

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // Results sent on this connection and not yet acknowledged.
  std::size_t in_flight() const;

 private:
  struct Entry {
    protocol::ResultItem item;
    bool sent = false;
    Clock::time_point sent_at{};
  };
  struct LeaseResults {
    std::string model_hash;
    std::map<std::uint64_t, Entry> by_individual;
  };
  std::map<std::uint64_t, LeaseResults> leases_;
  std::size_t size_ = 0;
};

}  // namespace strider::client
