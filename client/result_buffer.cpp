#include "client/result_buffer.hpp"

#include <algorithm>
#include <cassert>

namespace strider::client {

void ResultBuffer::add(std::uint64_t lease_id, const std::string& model_hash, protocol::ResultItem item) {
  LeaseResults& lease = leases_[lease_id];
  lease.model_hash = model_hash;
  const std::uint64_t id = item.individual_id;
  const auto [it, inserted] = lease.by_individual.insert_or_assign(id, Entry{std::move(item), false, {}});
  (void)it;
  if (inserted) ++size_;
}

std::vector<protocol::ResultBatch> ResultBuffer::take_due(Clock::time_point now,
                                                          Clock::duration resend_after,
                                                          std::size_t max_items) {
  assert(max_items >= 1 && max_items <= protocol::kMaxLeaseItems);
  std::vector<protocol::ResultBatch> batches;
  for (auto& [lease_id, lease] : leases_) {
    protocol::ResultBatch* batch = nullptr;
    for (auto& [id, e] : lease.by_individual) {
      if (e.sent && now - e.sent_at < resend_after) continue;
      if (batch == nullptr || batch->items.size() >= max_items) {
        batches.push_back(protocol::ResultBatch{lease_id, lease.model_hash, {}});
        batch = &batches.back();
      }
      batch->items.push_back(e.item);
      e.sent = true;
      e.sent_at = now;
    }
  }
  return batches;
}

ResultBuffer::Clock::time_point ResultBuffer::next_resend(Clock::duration resend_after) const {
  auto due = Clock::time_point::max();
  for (const auto& [lease_id, lease] : leases_)
    for (const auto& [id, e] : lease.by_individual)
      if (e.sent) due = std::min(due, e.sent_at + resend_after);
  return due;
}

bool ResultBuffer::has_unsent() const {
  for (const auto& [lease_id, lease] : leases_)
    for (const auto& [id, e] : lease.by_individual)
      if (!e.sent) return true;
  return false;
}

void ResultBuffer::mark_all_unsent() {
  for (auto& [lease_id, lease] : leases_)
    for (auto& [id, e] : lease.by_individual) e.sent = false;
}

std::size_t ResultBuffer::acknowledge(std::uint64_t lease_id,
                                      std::span<const std::uint64_t> individual_ids) {
  const auto it = leases_.find(lease_id);
  if (it == leases_.end()) return 0;
  std::size_t removed = 0;
  for (std::uint64_t id : individual_ids) removed += it->second.by_individual.erase(id);
  if (it->second.by_individual.empty()) leases_.erase(it);
  size_ -= removed;
  return removed;
}

std::size_t ResultBuffer::reject(std::uint64_t lease_id) {
  const auto it = leases_.find(lease_id);
  if (it == leases_.end()) return 0;
  std::size_t removed = std::erase_if(it->second.by_individual, [](const auto& kv) { return kv.second.sent; });
  if (it->second.by_individual.empty()) leases_.erase(it);
  size_ -= removed;
  return removed;
}

std::size_t ResultBuffer::in_flight() const {
  std::size_t n = 0;
  for (const auto& [lease_id, lease] : leases_)
    for (const auto& [id, e] : lease.by_individual) n += e.sent ? 1 : 0;
  return n;
}

}  // namespace strider::client
