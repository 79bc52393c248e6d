#include "server/sched/lease_table.hpp"

#include <algorithm>

namespace strider::sched {

const char* to_string(ResultVerdict verdict) {
  switch (verdict) {
    case ResultVerdict::kAccepted: return "accepted";
    case ResultVerdict::kDuplicate: return "duplicate";
    case ResultVerdict::kUnknownLease: return "unknown lease";
    case ResultVerdict::kNotInLease: return "item not in lease";
    case ResultVerdict::kWrongClient: return "lease belongs to another client";
  }
  return "?";
}

void LeaseTable::enqueue(WorkItem item) {
  const ItemId id = item.id;
  if (items_.count(id)) return;
  items_.emplace(id, ItemState{std::move(item), State::kQueued, 0});
  queue_.push_back(id);
  ++queued_;
}

std::optional<Lease> LeaseTable::issue(ClientId client, std::size_t max_items,
                                       Clock::time_point now) {
  if (max_items == 0) return std::nullopt;
  Lease lease;
  lease.client = client;
  lease.deadline = now + lease_duration_;
  std::vector<ItemId> skipped;  // queued but not for this client or model
  while (!queue_.empty() && lease.items.size() < max_items) {
    const ItemId id = queue_.front();
    queue_.pop_front();
    auto it = items_.find(id);
    if (it == items_.end() || it->second.state != State::kQueued) continue;  // stale entry
    const WorkItem& item = it->second.item;
    const bool other_model = !lease.items.empty() && item.model_hash != lease.items.front().model_hash;
    if (item.exclude_client == client || other_model) {
      skipped.push_back(id);
      continue;
    }
    lease.items.push_back(item);
  }
  // Skipped items keep their place at the front, in order.
  for (auto it = skipped.rbegin(); it != skipped.rend(); ++it) queue_.push_front(*it);
  if (lease.items.empty()) return std::nullopt;

  lease.id = next_lease_id_++;
  LeaseState state{client, lease.deadline, {}, true};
  for (const auto& item : lease.items) {
    auto& s = items_.at(item.id);
    s.state = State::kLeased;
    --queued_;
    s.lease = lease.id;
    state.items.push_back(item.id);
  }
  leases_.emplace(lease.id, std::move(state));
  return lease;
}

void LeaseTable::restore_expired_lease(LeaseId id, ClientId client, std::vector<WorkItem> items) {
  LeaseState state{client, Clock::time_point{}, {}, false};
  for (auto& item : items) {
    state.items.push_back(item.id);
    enqueue(std::move(item));
  }
  leases_[id] = std::move(state);
  next_lease_id_ = std::max(next_lease_id_, id + 1);
}

bool LeaseTable::heartbeat(LeaseId lease, ClientId client, Clock::time_point now) {
  auto it = leases_.find(lease);
  if (it == leases_.end() || !it->second.open || it->second.client != client) return false;
  it->second.deadline = now + lease_duration_;
  return true;
}

ResultVerdict LeaseTable::complete(LeaseId lease, ClientId client, ItemId item) {
  auto lit = leases_.find(lease);
  if (lit == leases_.end()) return ResultVerdict::kUnknownLease;
  LeaseState& ls = lit->second;
  if (ls.client != client) return ResultVerdict::kWrongClient;
  if (std::find(ls.items.begin(), ls.items.end(), item) == ls.items.end()) {
    return ResultVerdict::kNotInLease;
  }
  auto iit = items_.find(item);
  if (iit == items_.end() || iit->second.state == State::kFinished) return ResultVerdict::kDuplicate;
  ItemState& is = iit->second;
  // Re-queued or re-leased to someone else after an expiry: this result
  // wins; the queue entry goes stale and the other lease just loses the item.
  const LeaseId other_holder = is.state == State::kLeased && is.lease != lease ? is.lease : 0;
  if (is.state == State::kQueued) --queued_;
  is.state = State::kFinished;
  is.lease = 0;
  close_if_done(ls);
  if (other_holder != 0) {
    auto other = leases_.find(other_holder);
    if (other != leases_.end()) close_if_done(other->second);
  }
  return ResultVerdict::kAccepted;
}

void LeaseTable::close_if_done(LeaseState& lease) {
  if (!lease.open) return;
  lease.open = !std::all_of(lease.items.begin(), lease.items.end(), [&](ItemId i) {
    auto f = items_.find(i);
    return f == items_.end() || f->second.state == State::kFinished;
  });
}

bool LeaseTable::reclaim_now(LeaseId lease) {
  auto it = leases_.find(lease);
  if (it == leases_.end() || !it->second.open) return false;
  reclaim(lease, it->second);
  return true;
}

void LeaseTable::reclaim(LeaseId id, LeaseState& lease) {
  lease.open = false;
  // Front of the queue, in lease order: reclaimed work goes out first.
  for (auto it = lease.items.rbegin(); it != lease.items.rend(); ++it) {
    auto f = items_.find(*it);
    if (f == items_.end() || f->second.state != State::kLeased || f->second.lease != id) continue;
    f->second.state = State::kQueued;
    f->second.lease = 0;
    queue_.push_front(*it);
    ++queued_;
  }
}

std::vector<LeaseId> LeaseTable::expire(Clock::time_point now) {
  std::vector<LeaseId> reclaimed;
  for (auto& [id, lease] : leases_) {
    if (lease.open && lease.deadline <= now) reclaimed.push_back(id);
  }
  std::sort(reclaimed.begin(), reclaimed.end());  // deterministic queue order
  for (auto it = reclaimed.rbegin(); it != reclaimed.rend(); ++it) reclaim(*it, leases_.at(*it));
  return reclaimed;
}

void LeaseTable::drop_run(std::uint64_t run_id) {
  for (auto& [id, s] : items_) {
    if (s.item.run_id == run_id && s.state != State::kFinished) {
      if (s.state == State::kQueued) --queued_;
      s.state = State::kFinished;  // never handed out again; results ignored
      s.lease = 0;
    }
  }
}

void LeaseTable::forget(const std::vector<ItemId>& items) {
  for (ItemId id : items) {
    auto it = items_.find(id);
    if (it != items_.end() && it->second.state == State::kFinished) items_.erase(it);
  }
  for (auto it = leases_.begin(); it != leases_.end();) {
    const bool gone = !it->second.open &&
                      std::none_of(it->second.items.begin(), it->second.items.end(),
                                   [&](ItemId i) { return items_.count(i) != 0; });
    it = gone ? leases_.erase(it) : std::next(it);
  }
}

std::size_t LeaseTable::leases_open() const {
  return static_cast<std::size_t>(std::count_if(leases_.begin(), leases_.end(),
                                                [](const auto& kv) { return kv.second.open; }));
}

bool LeaseTable::is_finished(ItemId item) const {
  auto it = items_.find(item);
  return it == items_.end() || it->second.state == State::kFinished;
}

LeaseId LeaseTable::holder(ItemId item) const {
  auto it = items_.find(item);
  return it != items_.end() && it->second.state == State::kLeased ? it->second.lease : 0;
}

}  // namespace strider::sched
