#include "client/lease_book.hpp"

#include <algorithm>

namespace strider::client {

LeaseBook::Clock::duration LeaseBook::heartbeat_interval(std::chrono::milliseconds deadline) {
  // A quarter of the deadline leaves room for three lost or late heartbeats.
  const Clock::duration quarter = std::chrono::duration_cast<Clock::duration>(deadline) / 4;
  return std::max<Clock::duration>(quarter, std::chrono::milliseconds(1));
}

bool LeaseBook::add(std::uint64_t lease_id, const std::string& model_hash, std::size_t genomes,
                    std::chrono::milliseconds deadline, Clock::time_point now) {
  if (genomes == 0 || leases_.count(lease_id) != 0) return false;
  leases_.emplace(lease_id, Lease{model_hash, genomes, heartbeat_interval(deadline), now});
  outstanding_ += genomes;
  return true;
}

bool LeaseBook::genome_done(std::uint64_t lease_id) {
  const auto it = leases_.find(lease_id);
  if (it == leases_.end()) return false;
  --it->second.remaining;
  --outstanding_;
  if (it->second.remaining > 0) return false;
  leases_.erase(it);
  return true;
}

std::vector<std::uint64_t> LeaseBook::take_heartbeats(Clock::time_point now, bool all) {
  bool any_due = all;
  for (const auto& [id, l] : leases_) any_due = any_due || now >= l.extended_at + l.interval;
  std::vector<std::uint64_t> ids;
  if (!any_due) return ids;
  for (auto& [id, l] : leases_) {
    if (all || now >= l.extended_at + l.interval / 2) {
      ids.push_back(id);
      l.extended_at = now;
    }
  }
  return ids;
}

LeaseBook::Clock::time_point LeaseBook::next_heartbeat() const {
  auto due = Clock::time_point::max();
  for (const auto& [id, l] : leases_) due = std::min(due, l.extended_at + l.interval);
  return due;
}

const std::string* LeaseBook::model_hash(std::uint64_t lease_id) const {
  const auto it = leases_.find(lease_id);
  return it == leases_.end() ? nullptr : &it->second.model_hash;
}

std::uint32_t work_request_size(std::size_t outstanding, std::size_t threads, std::size_t batch,
                                std::uint64_t budget_left) {
  const std::size_t low = threads * batch;
  if (outstanding > low) return 0;
  const std::uint64_t want = std::min<std::uint64_t>(low, 2 * low - outstanding);
  return static_cast<std::uint32_t>(std::min(want, budget_left));
}

}  // namespace strider::client
