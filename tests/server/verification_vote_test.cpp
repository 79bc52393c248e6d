// Every verdict of the verification vote, alone (no run, no store): one
// verifier agreeing, a dispute, the third client siding with either, three
// different values; fitness compared bit for bit.
#include "server/coordinator/verification_vote.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace strider::server {
namespace {

constexpr std::int64_t kEvaluator = 1, kFirst = 2, kThird = 3;

// The verdict on `votes` about kEvaluator's claim of 12.5.
void expect_verdict(const std::vector<std::pair<std::int64_t, double>>& votes, VoteOutcome outcome, bool verified,
                    bool settled, std::int64_t liar) {
  const auto v = decide_vote(12.5, kEvaluator, votes);
  EXPECT_EQ(v.outcome, outcome);
  EXPECT_EQ(v.verified(), verified);
  EXPECT_EQ(v.settled(), settled);
  EXPECT_EQ(v.liar, liar);
}

TEST(VerificationVote, AFirstVerifierReproducingTheClaimVerifiesIt) {
  expect_verdict({{kFirst, 12.5}}, VoteOutcome::kVerified, /*verified=*/true, /*settled=*/true, 0);
}

TEST(VerificationVote, ADisagreementAsksAThirdClient) {
  expect_verdict({{kFirst, 11.0}}, VoteOutcome::kDisputed, /*verified=*/false, /*settled=*/false, 0);
}

TEST(VerificationVote, TheThirdSidingWithTheEvaluatorFlagsTheFirstVerifier) {
  expect_verdict({{kFirst, 11.0}, {kThird, 12.5}}, VoteOutcome::kFirstVerifierLied, /*verified=*/true, /*settled=*/true, kFirst);
}

TEST(VerificationVote, TheThirdSidingWithTheFirstVerifierFlagsTheEvaluator) {
  expect_verdict({{kFirst, 11.0}, {kThird, 11.0}}, VoteOutcome::kEvaluatorLied, /*verified=*/false, /*settled=*/true, kEvaluator);
}

TEST(VerificationVote, ThreeDifferentValuesLeaveItUnverifiedWithNoLiar) {
  expect_verdict({{kFirst, 11.0}, {kThird, 10.0}}, VoteOutcome::kUndecided, /*verified=*/false, /*settled=*/true, 0);
}

TEST(VerificationVote, ValuesAreComparedBitForBit) {
  // -0 and +0 are equal numbers but different results of a deterministic simulator.
  EXPECT_EQ(decide_vote(0.0, kEvaluator, {{kFirst, -0.0}}).outcome, VoteOutcome::kDisputed);
  // The last bit counts.
  EXPECT_EQ(decide_vote(1.0, kEvaluator, {{kFirst, std::nextafter(1.0, 2.0)}}).outcome, VoteOutcome::kDisputed);
  EXPECT_EQ(decide_vote(1.0, kEvaluator, {{kFirst, 1.0}}).outcome, VoteOutcome::kVerified);
}

}  // namespace
}  // namespace strider::server
