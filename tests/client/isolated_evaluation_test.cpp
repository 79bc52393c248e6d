// Crash isolation (client/isolated_evaluation.hpp): one persistent child
// per evaluator gives the in-process numbers bit for bit, for one model or
// several; a real ODE assertion, an abort and a hang each become a result
// with a clear text, the child is replaced and the process goes on; a
// child leaves no zombie, no descriptor and does not outlive its parent.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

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

std::size_t open_descriptors() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

// Gone, or a zombie waiting for whoever inherited it.
bool process_gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  if (!stat) return true;
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() && text[close + 2] == 'Z';
}

// Every test evaluates the short biped from a cache of its own, on a
// thread prepared for ODE.
class IsolatedEvaluation : public ::testing::Test {
 protected:
  void SetUp() override {
    sim::prepare_ode_for_this_thread();
    model = cached(cache, short_biped_text());
    ASSERT_TRUE(model);
  }
  ModelCache cache;
  std::shared_ptr<const CachedModel> model;
};

TEST_F(IsolatedEvaluation, OneChildGivesTheInProcessResultsBitForBit) {
  IsolatedEvaluator isolated;
  pid_t child = -1;
  for (std::uint64_t id = 1; id <= 4; ++id) {
    const protocol::LeaseItem item{id, random_biped_genome(id)};
    EXPECT_EQ(isolated.evaluate(*model, item), evaluate_lease_item(*model, item)) << "individual " << id;
    if (id == 1) child = isolated.child();
    EXPECT_EQ(isolated.child(), child);
  }
  EXPECT_GT(child, 0);
  EXPECT_EQ(isolated.children_started(), 1u);
}

TEST_F(IsolatedEvaluation, AChildTakesFurtherModelsByTheirTextAndKeepsThem) {
  const auto& first = model;
  std::string other_text = short_biped_text();
  const std::string from = "time_limit_s=\"0.3\"";
  ASSERT_NE(other_text.find(from), std::string::npos);
  other_text.replace(other_text.find(from), from.size(), "time_limit_s=\"0.2\"");
  const auto second = cached(cache, other_text);
  ASSERT_TRUE(second);
  IsolatedEvaluator isolated;
  for (std::uint64_t id = 1; id <= 4; ++id) {
    const CachedModel& m = id % 2 ? *first : *second;
    const protocol::LeaseItem item{id, random_biped_genome(id)};
    EXPECT_EQ(isolated.evaluate(m, item), evaluate_lease_item(m, item)) << "individual " << id;
  }
  EXPECT_EQ(isolated.children_started(), 1u);
}

TEST_F(IsolatedEvaluation, AnOdeAssertionIsADivergedResultAndTheChildIsReplaced) {
  // Past the loader's limits, as a server without them could send it: the
  // trunk of 1e-30 kg drives ODE into "assertion !bSafeNormalize4Fault".
  // Built in memory (no text), it reaches a child by a fork.
  CachedModel broken = *model;
  broken.hash = std::string(64, 'b');
  broken.text.clear();
  for (Segment& s : broken.model->segments)
    if (s.name == "trunk") s.mass_kg = 1e-30;
  IsolatedEvaluator isolated;
  const protocol::LeaseItem item{7, random_biped_genome(7)};
  EXPECT_EQ(isolated.evaluate(*model, item), evaluate_lease_item(*model, item));
  const protocol::ResultItem r = isolated.evaluate(broken, item);
  EXPECT_EQ(r.individual_id, 7u);
  EXPECT_EQ(r.status, EvaluationStatus::kDiverged) << r.error_text;
  EXPECT_EQ(r.error_text.rfind("the simulation diverged: the solver stopped: ODE internal error", 0), 0u) << r.error_text;
  EXPECT_NE(r.error_text.find("bSafeNormalize4Fault"), std::string::npos) << r.error_text;
  EXPECT_TRUE(r.fell);
  EXPECT_LE(r.fitness, 0.0);
  EXPECT_EQ(isolated.child(), -1) << "the child that met the assertion is gone";
  // A new child, still exact.
  EXPECT_EQ(isolated.evaluate(*model, item), evaluate_lease_item(*model, item));
  EXPECT_EQ(isolated.children_started(), 3u);  // first, broken (a fork for a text-less model), replacement
}

TEST_F(IsolatedEvaluation, ACrashOrAHangIsAnErrorItem) {
  const protocol::LeaseItem item{9, random_biped_genome(9)};
  IsolationOptions aborting;
  aborting.abort_in_child = true;
  IsolatedEvaluator crashing(aborting);
  for (int i = 0; i < 2; ++i) {
    const protocol::ResultItem crashed = crashing.evaluate(*model, item);
    EXPECT_EQ(crashed.status, EvaluationStatus::kError);
    EXPECT_EQ(crashed.error_text, "evaluation of individual 9 crashed (signal 6, Aborted); the client carries on");
    EXPECT_EQ(crashed.fitness, 0.0);
  }
  EXPECT_EQ(crashing.children_started(), 2u);

  IsolationOptions impatient;
  impatient.deadline = std::chrono::seconds(0);
  IsolatedEvaluator hanging(impatient);
  const protocol::ResultItem late = hanging.evaluate(*model, item);
  EXPECT_EQ(late.status, EvaluationStatus::kError);
  EXPECT_EQ(late.error_text, "evaluation of individual 9 did not finish within 0 s and was stopped");
  EXPECT_EQ(hanging.child(), -1);

  // A child killed from outside while idle is replaced at the next item.
  IsolatedEvaluator isolated;
  EXPECT_EQ(isolated.evaluate(*model, item), evaluate_lease_item(*model, item));
  const pid_t killed = isolated.child();
  ::kill(killed, SIGKILL);
  for (int i = 0; i < 500 && !process_gone(killed); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(isolated.evaluate(*model, item), evaluate_lease_item(*model, item));
  EXPECT_EQ(isolated.children_started(), 2u);
}

TEST_F(IsolatedEvaluation, NoZombieNoDescriptorLeftAndNoChildOutlivesItsParent) {
  const protocol::LeaseItem item{3, random_biped_genome(3)};
  const std::size_t fds_before = open_descriptors();
  pid_t child = -1;
  {
    IsolatedEvaluator isolated;
    isolated.evaluate(*model, item);
    child = isolated.child();
    IsolatedEvaluator second;  // a sibling child holds none of the first's descriptors
    second.evaluate(*model, item);
    EXPECT_EQ(open_descriptors(), fds_before + 2);
  }
  EXPECT_EQ(open_descriptors(), fds_before);
  errno = 0;
  EXPECT_EQ(::waitpid(child, nullptr, WNOHANG), -1) << "reaped already";
  EXPECT_EQ(errno, ECHILD);

  // A parent that dies without cleaning up (here a forked helper that
  // _exits) takes its evaluation child with it.
  int report[2];
  ASSERT_EQ(::pipe(report), 0);
  const pid_t helper = ::fork();
  ASSERT_GE(helper, 0);
  if (helper == 0) {
    ::close(report[0]);
    auto* isolated = new IsolatedEvaluator;  // never destroyed
    isolated->evaluate(*model, item);
    const pid_t c = isolated->child();
    (void)!::write(report[1], &c, sizeof c);
    ::_exit(0);
  }
  ::close(report[1]);
  pid_t orphan = -1;
  ASSERT_EQ(::read(report[0], &orphan, sizeof orphan), static_cast<ssize_t>(sizeof orphan));
  ::close(report[0]);
  ::waitpid(helper, nullptr, 0);
  ASSERT_GT(orphan, 0);
  bool gone = false;
  for (int i = 0; i < 500 && !gone; ++i) {
    gone = process_gone(orphan);
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "evaluation child " << orphan << " outlived its parent";
}

}  // namespace
}  // namespace strider::client
