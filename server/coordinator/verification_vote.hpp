#pragma once
// The verdict on one re-evaluated result (docs/server.md "Verification"), as
// a pure function of what the clients reported: the evaluator's claimed
// fitness and each verifier's, compared bit for bit (the simulator is
// deterministic on a build). One verifier agreeing verifies the result; a
// disagreement asks a third client, whose answer decides who is in the
// minority; three different values leave the result unverified.
#include <cstdint>
#include <utility>
#include <vector>

namespace strider::server {

enum class VoteOutcome {
  kVerified,          // the first verifier reproduced the claim
  kDisputed,          // the first verifier did not: ask a third client
  kFirstVerifierLied, // the third reproduced the claim: the first verifier is the liar
  kEvaluatorLied,     // the third agreed with the first verifier: the evaluator is the liar
  kUndecided,         // three different values: no verdict
};

struct VoteVerdict {
  VoteOutcome outcome = VoteOutcome::kDisputed;
  std::int64_t liar = 0;  // the client in the minority (kFirstVerifierLied, kEvaluatorLied), else 0
  bool verified() const { return outcome == VoteOutcome::kVerified || outcome == VoteOutcome::kFirstVerifierLied; }
  bool settled() const { return outcome != VoteOutcome::kDisputed; }
};

// votes: (verifier, fitness) in arrival order, at least one; only the first
// two count.
VoteVerdict decide_vote(double claimed, std::int64_t evaluator,
                        const std::vector<std::pair<std::int64_t, double>>& votes);

}  // namespace strider::server
