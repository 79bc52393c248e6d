// Crash isolation (client/isolated_evaluation.hpp): the child's numbers are
// the in-process ones bit for bit; a real ODE assertion, an abort and a
// hang each become a result with a clear text, and the process goes on.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "client/isolated_evaluation.hpp"
#include "client/item_evaluator.hpp"
#include "common/core/sha256.hpp"
#include "common/sim/ode_runtime.hpp"
#include "tests/client/test_models.hpp"

namespace strider::client {
namespace {

using protocol::EvaluationStatus;
using testing::random_biped_genome;
using testing::short_biped_text;

std::shared_ptr<const CachedModel> cached(ModelCache& cache, const std::string& text) {
  auto r = cache.add(sha256_hex(text), text);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : to_string(r.errors()));
  return r.ok() ? r.value() : nullptr;
}

TEST(IsolatedEvaluation, GivesTheInProcessResultBitForBit) {
  sim::prepare_ode_for_this_thread();
  ModelCache cache;
  const auto model = cached(cache, short_biped_text());
  ASSERT_TRUE(model);
  using Clock = std::chrono::steady_clock;
  Clock::duration isolated{}, in_process{};
  for (std::uint64_t id = 1; id <= 3; ++id) {
    const protocol::LeaseItem item{id, random_biped_genome(id)};
    const auto t0 = Clock::now();
    const protocol::ResultItem a = evaluate_isolated(*model, item);
    const auto t1 = Clock::now();
    const protocol::ResultItem b = evaluate_lease_item(*model, item);
    isolated += t1 - t0;
    in_process += Clock::now() - t1;
    EXPECT_EQ(a, b) << "individual " << id;
  }
  // A figure, not a check (timing on a shared machine): the fork's cost.
  std::printf("isolated / in-process wall time over 3 evaluations of 3000 steps: %.3f\n",
              std::chrono::duration<double>(isolated).count() / std::chrono::duration<double>(in_process).count());
}

TEST(IsolatedEvaluation, AnOdeAssertionIsADivergedResultAndTheProcessGoesOn) {
  sim::prepare_ode_for_this_thread();
  ModelCache cache;
  const auto model = cached(cache, short_biped_text());
  ASSERT_TRUE(model);
  // Past the loader's limits, as a server without them could send it: the
  // trunk of 1e-30 kg drives ODE into "assertion !bSafeNormalize4Fault".
  CachedModel broken = *model;
  for (Segment& s : broken.model->segments)
    if (s.name == "trunk") s.mass_kg = 1e-30;
  const protocol::LeaseItem item{7, random_biped_genome(7)};
  const protocol::ResultItem r = evaluate_isolated(broken, item);
  EXPECT_EQ(r.individual_id, 7u);
  EXPECT_EQ(r.status, EvaluationStatus::kDiverged) << r.error_text;
  EXPECT_EQ(r.error_text.rfind("the simulation diverged: the solver stopped: ODE internal error", 0), 0u) << r.error_text;
  EXPECT_NE(r.error_text.find("bSafeNormalize4Fault"), std::string::npos) << r.error_text;
  EXPECT_TRUE(r.fell);
  EXPECT_LE(r.fitness, 0.0);
  // Still here, and still exact.
  EXPECT_EQ(evaluate_isolated(*model, item), evaluate_lease_item(*model, item));
}

TEST(IsolatedEvaluation, ACrashOrAHangIsAnErrorItem) {
  sim::prepare_ode_for_this_thread();
  ModelCache cache;
  const auto model = cached(cache, short_biped_text());
  ASSERT_TRUE(model);
  const protocol::LeaseItem item{9, random_biped_genome(9)};
  IsolationOptions aborting;
  aborting.abort_in_child = true;
  const protocol::ResultItem crashed = evaluate_isolated(*model, item, aborting);
  EXPECT_EQ(crashed.status, EvaluationStatus::kError);
  EXPECT_EQ(crashed.error_text, "evaluation of individual 9 crashed (signal 6, Aborted); the client carries on");
  EXPECT_EQ(crashed.fitness, 0.0);

  IsolationOptions impatient;
  impatient.deadline = std::chrono::seconds(0);
  const protocol::ResultItem late = evaluate_isolated(*model, item, impatient);
  EXPECT_EQ(late.status, EvaluationStatus::kError);
  EXPECT_EQ(late.error_text, "evaluation of individual 9 did not finish within 0 s and was stopped");
}

}  // namespace
}  // namespace strider::client
