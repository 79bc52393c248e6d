#pragma once
// Work leasing: which evaluations are waiting, which are out with which
// client until when, and which are finished. Pure bookkeeping with explicit
// time, no sockets or database, so every fault case is unit-testable.
//
// An item is one evaluation of one genome (an individual, or a verification
// re-evaluation of a candidate best). Items go out in batches ("leases") with
// a deadline; a heartbeat extends it; an expired lease puts its unfinished
// items back at the front of the queue. The lease stays known, so a late
// result from the original client is still accepted if the item is not
// finished by then (its fitness is deterministic; nothing is computed twice
// in vain). Results are idempotent: a resend of a finished item is a
// duplicate, acknowledged and ignored.
//
// Lease ids are issued from a counter the owner may seed from the database,
// so ids stay unique across server restarts.
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace strider::sched {

using Clock = std::chrono::steady_clock;
using ClientId = std::uint64_t;
using LeaseId = std::uint64_t;
using ItemId = std::uint64_t;

struct WorkItem {
  ItemId id = 0;
  std::uint64_t run_id = 0;
  std::string model_hash;
  std::vector<double> genome;
  // A verification item must go to a client other than this one (0: any).
  ClientId exclude_client = 0;
};

struct Lease {
  LeaseId id = 0;
  ClientId client = 0;
  Clock::time_point deadline;
  std::vector<WorkItem> items;  // all of one model
};

enum class ResultVerdict {
  kAccepted,      // first result for an unfinished item of this lease
  kDuplicate,     // item already finished (a resend): acknowledge, ignore
  kUnknownLease,  // lease id never issued (or forgotten)
  kNotInLease,    // item was not part of this lease
  kWrongClient,   // lease belongs to another client
};

const char* to_string(ResultVerdict verdict);

class LeaseTable {
 public:
  explicit LeaseTable(Clock::duration lease_duration, LeaseId first_lease_id = 1)
      : lease_duration_(lease_duration), next_lease_id_(first_lease_id) {}

  // Adds an item at the back of the queue (ignored if the id is known).
  void enqueue(WorkItem item);
  // Up to max_items queued items of one model for `client`, or nothing.
  std::optional<Lease> issue(ClientId client, std::size_t max_items, Clock::time_point now);
  // Re-creates a lease found outstanding in the database after a restart:
  // known (its client's late results are accepted) but already expired, so
  // its items are queued again at once.
  void restore_expired_lease(LeaseId id, ClientId client, std::vector<WorkItem> items);
  // Extends the lease's deadline; false if the lease is not open for client.
  bool heartbeat(LeaseId lease, ClientId client, Clock::time_point now);
  // Records a result for one item.
  ResultVerdict complete(LeaseId lease, ClientId client, ItemId item);
  // Re-queues the unfinished items of every open lease past its deadline;
  // returns the ids of the leases reclaimed.
  std::vector<LeaseId> expire(Clock::time_point now);
  // Reclaims an open lease at once (its client is known to be gone): its
  // unfinished items go to the front of the queue; late results are still
  // accepted. False if the lease is not open.
  bool reclaim_now(LeaseId lease);
  // Drops every unfinished item of a run (paused or cancelled).
  void drop_run(std::uint64_t run_id);
  // Forgets finished items and closed leases that hold only finished items.
  void forget(const std::vector<ItemId>& items);

  std::size_t queued() const { return queued_; }  // O(1): asked on every lease
  std::size_t leases_open() const;
  LeaseId next_lease_id() const { return next_lease_id_; }
  bool is_finished(ItemId item) const;
  // The open lease currently holding an item (0 when queued or finished).
  LeaseId holder(ItemId item) const;

 private:
  enum class State { kQueued, kLeased, kFinished };
  struct ItemState {
    WorkItem item;
    State state = State::kQueued;
    LeaseId lease = 0;  // current holder while kLeased
  };
  struct LeaseState {
    ClientId client = 0;
    Clock::time_point deadline;
    std::vector<ItemId> items;
    bool open = true;  // false once expired or all items finished
  };
  void reclaim(LeaseId id, LeaseState& lease);
  // Closes the lease once all of its items are finished (through it or not).
  void close_if_done(LeaseState& lease);

  Clock::duration lease_duration_;
  LeaseId next_lease_id_;
  std::deque<ItemId> queue_;  // lazily skips items no longer queued
  std::size_t queued_ = 0;    // items in state kQueued
  std::unordered_map<ItemId, ItemState> items_;
  std::unordered_map<LeaseId, LeaseState> leases_;
};

}  // namespace strider::sched
