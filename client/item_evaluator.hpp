#pragma once
// One lease item -> one ResultItem, never failing: a genome that does not
// fit the model, an evaluation error or a non-finite number becomes an item
// with status error, a clear text and finite placeholder numbers (all 0;
// docs/protocol.md: the server decides what a failed evaluation scores).
// Safe to call from any simulation thread (the thread must have called
// strider::sim::prepare_ode_for_this_thread() before simulating).
#include <cstdint>
#include <string>

#include "client/model_cache.hpp"
#include "common/protocol/messages.hpp"

namespace strider::client {

// Simulation: strider::sim::evaluate with default options; the item's
// numbers are the EvaluationResult's, bit for bit (fall_time_s is the
// simulated duration when the model did not fall). A run that went
// non-finite or implausible is status diverged, scored as evaluate() does. Synthetic
// objective: fitness = objective value, metrics 0, fell false.
protocol::ResultItem evaluate_lease_item(const CachedModel& model, const protocol::LeaseItem& item);

// An item with status error, every number 0 and `text` (made valid for the
// wire: non-empty, at most kMaxTextBytes, cut at a UTF-8 boundary).
protocol::ResultItem error_item(std::uint64_t individual_id, std::string text);

}  // namespace strider::client
