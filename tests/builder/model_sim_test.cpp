// Simulation checks of the committed models (needs strider_sim): held at
// the trunk under constant moderate activation nothing explodes in 1 s, and
// each model runs with a neutral genome.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/sim_world.hpp"
#include "tests/builder/committed_model.hpp"
#include "tests/builder/held_model.hpp"

namespace strider::builder {
namespace {

using namespace testing;  // strider::builder::testing

// "Held at the trunk": the trunk fixed to the world, at rest, lifted one leg
// length so the feet hang clear of the ground, under gravity.
TEST(ModelSim, HeldAtTheTrunkWithConstantActivationStaysFiniteAndWithinLimits) {
  for (const char* name : kSpecies) {
    CompiledModel m = load_committed_model(name);
    lift_clear_at_rest(m);
    sim::SimWorld world(m, trunk_held());
    const std::vector<double> excitation(m.muscles.size(), 0.3);
    std::vector<double> q = start_angles(m);
    const auto steps = static_cast<std::size_t>(std::llround(1.0 / world.dt_s()));
    bool ok = true;
    for (std::size_t i = 0; i < steps && ok; ++i) {
      const sim::StepReport r = world.step(excitation);
      ok = !r.solver_trouble && world.state_finite();
      EXPECT_FALSE(r.solver_trouble) << name << " " << r.solver_message;
      EXPECT_TRUE(world.state_finite()) << name << " at step " << i;
      for (std::size_t j = 0; j < m.joints.size() && ok; ++j) {
        const Joint& jt = m.joints[j];
        q[j] = followed_angle(world, jt, q[j]);
        const bool inside = q[j] > jt.lo_rad - 0.05 && q[j] < jt.hi_rad + 0.05;
        EXPECT_TRUE(inside) << name << " " << jt.name << " = " << q[j] << " rad at t = " << world.time_s();
        ok = inside;
      }
    }
    for (std::size_t s = 0; s < m.segments.size(); ++s) {
      EXPECT_LT(world.velocity_m_s(SegmentIndex{s}).norm(), 100.0) << name << " " << m.segments[s].name;
    }
  }
}

TEST(ModelSim, EachModelSimulatesWithANeutralGenome) {
  for (const char* name : kSpecies) {
    const CompiledModel m = load_committed_model(name);
    const genome::GenomeLayout layout(m);
    ASSERT_EQ(layout.gene_count(), 61u) << name;
    genome::Genome g(layout.gene_count());
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = 0.5 * (layout.bounds(i).lo + layout.bounds(i).hi);
    const auto r = sim::evaluate(m, g);
    ASSERT_TRUE(r.ok()) << name << "\n" << to_string(r.errors());
    EXPECT_TRUE(std::isfinite(r->fitness)) << name;
    EXPECT_GT(r->steps, 0u) << name;
    EXPECT_NEAR(r->leg_length_m, m.leg_length_m, 1e-12) << name;
    std::printf("%-14s neutral genome: %s after %.3f s (%s), distance %.3f m\n", name,
                r->fell ? "fell" : "ran", r->duration_s, r->fall_reason.c_str(), r->distance_m);
  }
}

}  // namespace
}  // namespace strider::builder
