#include "server/coordinator/verification_vote.hpp"

#include <bit>

namespace strider::server {
namespace {
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
}  // namespace

VoteVerdict decide_vote(double claimed, std::int64_t evaluator,
                        const std::vector<std::pair<std::int64_t, double>>& votes) {
  const auto& [first, first_fitness] = votes.at(0);
  if (votes.size() == 1) return {same_bits(first_fitness, claimed) ? VoteOutcome::kVerified : VoteOutcome::kDisputed, 0};
  const double third = votes[1].second;
  if (same_bits(third, claimed)) return {VoteOutcome::kFirstVerifierLied, first};
  if (same_bits(third, first_fitness)) return {VoteOutcome::kEvaluatorLied, evaluator};
  return {VoteOutcome::kUndecided, 0};
}

}  // namespace strider::server
