#pragma once
// The leases this client is working on: how many of their genomes are not
// yet evaluated (the work queue depth that decides when to ask for more),
// and when each needs its next Heartbeat. A lease leaves the book when its
// last genome is evaluated; its results live on in the ResultBuffer.
// Pure bookkeeping with explicit time; single-threaded.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace strider::client {

class LeaseBook {
 public:
  using Clock = std::chrono::steady_clock;

  // A lease of `genomes` genomes received at `now`, due within deadline
  // (relative to receipt). False (and nothing recorded) if the id is
  // already in the book.
  bool add(std::uint64_t lease_id, const std::string& model_hash, std::size_t genomes,
           std::chrono::milliseconds deadline, Clock::time_point now);

  // One genome of the lease has been evaluated. Returns true when that was
  // its last one (the lease has left the book). Unknown ids: false.
  bool genome_done(std::uint64_t lease_id);

  // The leases whose heartbeat is due at `now` (a quarter of the deadline
  // after receipt or the last heartbeat), or every lease when `all`; the
  // returned leases count as extended at `now`. When any lease is due,
  // every lease within half its interval of being due is included too, so
  // heartbeats travel together.
  std::vector<std::uint64_t> take_heartbeats(Clock::time_point now, bool all = false);
  // When the next heartbeat falls due (time_point::max() when empty).
  Clock::time_point next_heartbeat() const;

  std::size_t outstanding_genomes() const { return outstanding_; }
  bool empty() const { return leases_.empty(); }
  bool contains(std::uint64_t lease_id) const { return leases_.count(lease_id) != 0; }
  std::size_t size() const { return leases_.size(); }
  const std::string* model_hash(std::uint64_t lease_id) const;

  // The interval between heartbeats for a deadline: deadline / 4, >= 1 ms.
  static Clock::duration heartbeat_interval(std::chrono::milliseconds deadline);

 private:
  struct Lease {
    std::string model_hash;
    std::size_t remaining = 0;
    Clock::duration interval{};
    Clock::time_point extended_at{};
  };
  std::map<std::uint64_t, Lease> leases_;
  std::size_t outstanding_ = 0;
};

// How many genomes to ask for, given `outstanding` genomes not yet
// evaluated: nothing while more than threads x batch are queued (every
// thread still has a batch ahead of it), else enough to bring the queue to
// 2 x threads x batch but at most threads x batch; never more than
// `budget_left` (a --max-evaluations limit; UINT64_MAX when none).
std::uint32_t work_request_size(std::size_t outstanding, std::size_t threads, std::size_t batch,
                                std::uint64_t budget_left);

}  // namespace strider::client
