// Every verdict of the verification vote, alone (no run, no store): one
// verifier agreeing, a dispute, the third client siding with either, three
// different values; fitness compared bit for bit.
#include "server/coordinator/verification_vote.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace strider::server {
namespace {

constexpr std::int64_t kEvaluator = 1, kFirst = 2, kThird = 3;

TEST(VerificationVote, AFirstVerifierReproducingTheClaimVerifiesIt) {
  const auto v = decide_vote(12.5, kEvaluator, {{kFirst, 12.5}});
  EXPECT_EQ(v.outcome, VoteOutcome::kVerified);
  EXPECT_TRUE(v.verified());
  EXPECT_TRUE(v.settled());
  EXPECT_EQ(v.liar, 0);
}

TEST(VerificationVote, ADisagreementAsksAThirdClient) {
  const auto v = decide_vote(12.5, kEvaluator, {{kFirst, 11.0}});
  EXPECT_EQ(v.outcome, VoteOutcome::kDisputed);
  EXPECT_FALSE(v.verified());
  EXPECT_FALSE(v.settled());
  EXPECT_EQ(v.liar, 0);
}

TEST(VerificationVote, TheThirdSidingWithTheEvaluatorFlagsTheFirstVerifier) {
  const auto v = decide_vote(12.5, kEvaluator, {{kFirst, 11.0}, {kThird, 12.5}});
  EXPECT_EQ(v.outcome, VoteOutcome::kFirstVerifierLied);
  EXPECT_TRUE(v.verified());
  EXPECT_TRUE(v.settled());
  EXPECT_EQ(v.liar, kFirst);
}

TEST(VerificationVote, TheThirdSidingWithTheFirstVerifierFlagsTheEvaluator) {
  const auto v = decide_vote(12.5, kEvaluator, {{kFirst, 11.0}, {kThird, 11.0}});
  EXPECT_EQ(v.outcome, VoteOutcome::kEvaluatorLied);
  EXPECT_FALSE(v.verified());
  EXPECT_TRUE(v.settled());
  EXPECT_EQ(v.liar, kEvaluator);
}

TEST(VerificationVote, ThreeDifferentValuesLeaveItUnverifiedWithNoLiar) {
  const auto v = decide_vote(12.5, kEvaluator, {{kFirst, 11.0}, {kThird, 10.0}});
  EXPECT_EQ(v.outcome, VoteOutcome::kUndecided);
  EXPECT_FALSE(v.verified());
  EXPECT_TRUE(v.settled());
  EXPECT_EQ(v.liar, 0);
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
