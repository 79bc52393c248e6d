// Gait morphing: a state captured at the end of a whole cycle, started as a
// model's <start_state>, continues the motion it came from.
#include "common/sim/gait_morph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "common/genome/genome_file.hpp"
#include "common/model/model_loader.hpp"
#include "common/model/model_variant.hpp"
#include "common/sim/evaluation.hpp"
#include "tests/support/result_value.hpp"

namespace strider::sim {
namespace {

using strider::testing::value_or_failure;

// models/homo.xml at the step the fixture gait was found at.
const CompiledModel& homo() {
  static const CompiledModel m = [] {
    ModelVariant v;
    v.reason = "test";
    v.dt_s = 1e-3;
    const CompiledModel base = value_or_failure(load_model_file(STRIDER_MODELS_DIR "/homo.xml"));
    return value_or_failure(make_model_variant(base, v));
  }();
  return m;
}

const genome::Genome& gait() {
  static const genome::Genome g =
      value_or_failure(genome::load_genome_file(STRIDER_TESTS_DIR "/sim/data/homo-gait.genome"));
  return g;
}

TEST(GaitMorph, CapturedStateContinuesTheMotion) {
  const CompiledModel& m = homo();
  EvaluationOptions o;
  o.capture_at_cycle = 3;
  o.kinematics_interval_s = m.world.dt_s;  // a frame every step
  const auto original = evaluate(m, gait(), o);
  ASSERT_TRUE(original.ok()) << to_string(original.errors());
  ASSERT_FALSE(original.value().fell) << original.value().fall_reason;
  ASSERT_TRUE(original.value().captured.has_value());
  const StartState& s = *original.value().captured;
  ASSERT_EQ(s.bodies.size(), m.segments.size());
  ASSERT_EQ(s.muscles.size(), m.muscles.size());

  ModelVariant v;
  v.reason = "test";
  v.start_state = s;
  const auto morphed = make_model_variant(m, v);
  ASSERT_TRUE(morphed.ok()) << to_string(morphed.errors());
  EvaluationOptions c;
  c.kinematics_interval_s = m.world.dt_s;
  c.time_limit_s = m.world.time_limit_s - original.value().captured_time_s;
  const auto continued = evaluate(morphed.value(), gait(), c);
  ASSERT_TRUE(continued.ok()) << to_string(continued.errors());
  ASSERT_FALSE(continued.value().fell) << continued.value().fall_reason << continued.value().diverged_reason;

  // Frame k of the continuation is frame n + k of the original, n the capture step.
  const auto& a = original.value().kinematics.frames;
  const auto& b = continued.value().kinematics.frames;
  const auto n = static_cast<std::size_t>(std::llround(original.value().captured_time_s / m.world.dt_s));
  ASSERT_GT(a.size(), n + 500);
  ASSERT_GT(b.size(), 500u);
  double worst_after_10ms = 0, worst_after_500ms = 0;
  for (std::size_t k = 0; k <= 500; ++k)
    for (std::size_t i = 0; i < a[n + k].values.size(); ++i) {
      const double d = std::fabs(a[n + k].values[i] - b[k].values[i]);
      if (k <= 10) worst_after_10ms = std::max(worst_after_10ms, d);
      worst_after_500ms = std::max(worst_after_500ms, d);
    }
  std::printf("continuation: largest point difference %.3g m after 10 ms, %.3g m after 500 ms\n", worst_after_10ms,
              worst_after_500ms);
  // Not bit for bit (angles and path lengths pass through text-exact
  // numbers but are recomputed), but the same motion.
  EXPECT_LT(worst_after_10ms, 1e-12);
  EXPECT_LT(worst_after_500ms, 1e-9);
  // The same gait: it covers the rest of the original run's distance.
  const auto& columns = original.value().kinematics.columns;
  const auto x = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), "trunk_com_x") - columns.begin());
  ASSERT_LT(x, columns.size());
  const double rest = original.value().distance_m - (a[n].values[x] - a[0].values[x]);
  EXPECT_NEAR(continued.value().distance_m, rest, 1e-9);
}

TEST(GaitMorph, MorphedModelStartsAtTheEndOfTheLastWholeCycle) {
  const auto r = morph_model(homo(), gait(), "homo-gait.genome");
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  const MorphedModel& mm = r.value();
  const double cycle = gait()[0];
  EXPECT_EQ(mm.cycle, static_cast<std::size_t>(std::floor(homo().world.time_limit_s / cycle)));
  EXPECT_NEAR(mm.time_s, static_cast<double>(mm.cycle) * cycle, homo().world.dt_s);
  ASSERT_TRUE(mm.model.start_state.has_value());
  const double phase = mm.model.start_state->phase;
  EXPECT_TRUE(phase < 0.01 || phase > 0.99) << phase;  // where the cycle begins again
  EXPECT_EQ(mm.model.segments[mm.model.trunk.value].initial_com_m.x(), 0.0);
  EXPECT_NE(mm.model.content_hash, homo().content_hash);
  // The file is an ordinary model: it reloads to the same model.
  const auto again = load_model_text(mm.model.text, "morphed.xml");
  ASSERT_TRUE(again.ok()) << to_string(again.errors());
  EXPECT_EQ(again.value().content_hash, mm.model.content_hash);
}

// Compsognathus's committed campaign round 37 (results/compsognathus/):
// the state at the end of the fourth-last of its 21 whole cycles has a
// joint drifted apart beyond the loader's tolerance.
TEST(GaitMorph, ACycleEndThatIsNotAValidStartIsPassedOver) {
  const CompiledModel m =
      value_or_failure(load_model_file(STRIDER_TESTS_DIR "/sim/data/compsognathus-round-37.xml"));
  const genome::Genome g =
      value_or_failure(genome::load_genome_file(STRIDER_TESTS_DIR "/sim/data/compsognathus-round-37.genome"));
  const auto last = morph_model(m, g, "round-37");
  ASSERT_TRUE(last.ok()) << to_string(last.errors());
  const std::size_t k = last.value().cycle;
  ASSERT_GT(k, 5u);
  // The provenance note of a morph, and the whole cycle it starts from.
  const auto morph = [&](std::size_t back) {
    const auto r = morph_model(m, g, "round-37", back);
    EXPECT_TRUE(r.ok()) << back << ": " << to_string(r.errors());
    if (!r.ok()) return std::tuple<std::size_t, std::string, std::string>{0, "", ""};
    std::string note;
    for (const auto& p : r.value().model.provenance)
      if (p.what == "start_state") note = p.note;
    return std::tuple{r.value().cycle, note, r.value().skipped};
  };
  for (std::size_t back = 0; back < 3; ++back) {
    const auto [cycle, note, skipped] = morph(back);
    EXPECT_EQ(cycle, k - back);
    EXPECT_EQ(note.find("skipped"), std::string::npos) << note;
    EXPECT_EQ(skipped, "");
  }
  // Cycle k - 3 is passed over, not counted: three steps back is k - 4.
  ModelVariant at;
  at.reason = "test";
  at.start_state = *value_or_failure(evaluate(m, g, [&] {
                      EvaluationOptions o;  // as morph_model runs it
                      o.start_speed_factors = {1.0};
                      o.step_factors = {1.0};
                      o.capture_at_cycle = k - 3;
                      return o;
                    }())).captured;
  const auto misfit = make_model_variant(m, at);
  ASSERT_FALSE(misfit.ok());
  EXPECT_NE(to_string(misfit.errors()).find("is pulled apart by"), std::string::npos) << to_string(misfit.errors());
  const auto [cycle, note, skipped] = morph(3);
  EXPECT_EQ(cycle, k - 4);
  const std::string why = "the end of whole cycle " + std::to_string(k - 3) + " was skipped (joint '";
  EXPECT_NE(note.find(why), std::string::npos) << note;
  EXPECT_EQ(skipped.rfind(why, 0), 0u) << skipped;
  // Every cycle end used up: the error counts the valid ones.
  const auto none = morph_model(m, g, "round-37", k - 1);
  ASSERT_FALSE(none.ok());
  const std::string e = to_string(none.errors());
  EXPECT_NE(e.find("the run has " + std::to_string(k) + " whole cycles, "), std::string::npos) << e;
  EXPECT_NE(e.find(" of whose ends are a valid start, not " + std::to_string(k)), std::string::npos) << e;
}

TEST(GaitMorph, AFallingGaitCannotBeMorphed) {
  genome::Genome g = gait();
  for (std::size_t i = 1; i < g.size(); ++i) g[i] = 0;  // all muscles off: it collapses
  const auto r = morph_model(homo(), g, "limp.genome");
  ASSERT_FALSE(r.ok());
  const std::string e = to_string(r.errors());
  EXPECT_NE(e.find("cannot morph model homo: the gait falls at t = "), std::string::npos) << e;
}

}  // namespace
}  // namespace strider::sim
