#include "common/sim/sim_world.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/model/model_loader.hpp"

namespace strider::sim {
namespace {

CompiledModel single_body() {
  CompiledModel m;
  m.world.dt_s = 1e-3;
  Segment s;
  s.name = "trunk";
  s.mass_kg = 2;
  s.inertia_kg_m2 = 0.1;
  s.length_m = 0.5;
  s.com_m = Vec2(0.25, 0);
  s.initial_com_m = Vec2(0, 10);
  m.segments.push_back(s);
  return m;
}

TEST(SimWorld, GravityDropMatchesFreeFall) {
  const CompiledModel m = single_body();
  SimWorld w(m, {});
  const std::size_t n = 1000;  // 1 s
  for (std::size_t i = 0; i < n; ++i) w.step({});
  const double t = w.time_s(), dt = w.dt_s(), g = 9.81;
  EXPECT_DOUBLE_EQ(t, 1.0);
  // ODE integrates semi-implicitly (v first, then x with the new v):
  // y_n = y0 - g dt^2 n (n + 1) / 2 = y0 - g t^2 / 2 - g t dt / 2.
  EXPECT_NEAR(w.com_m(SegmentIndex(0)).y(), 10 - g * dt * dt * n * (n + 1) / 2, 1e-9);
  EXPECT_NEAR(10 - w.com_m(SegmentIndex(0)).y(), g * t * t / 2, g * t * dt / 2 + 1e-9);
  EXPECT_NEAR(w.velocity_m_s(SegmentIndex(0)).y(), -g * t, 1e-9);
  EXPECT_EQ(w.com_m(SegmentIndex(0)).x(), 0.0);
  EXPECT_EQ(w.angle_rad(SegmentIndex(0)), 0.0);
}

TEST(SimWorld, RestsOnGroundContact) {
  CompiledModel m = single_body();
  m.segments[0].initial_com_m = Vec2(0.25, 0.05);
  Contact c;
  c.name = "a";
  c.point_m = Vec2(0, 0);
  m.contacts.push_back(c);
  c.name = "b";
  c.point_m = Vec2(0.5, 0);
  m.contacts.push_back(c);
  m.segments[0].initial_com_m = Vec2(0.25, 0.0);
  m.world.contact_stiffness_n_m = 1e5;
  m.world.contact_damping_n_s_m = 1e3;
  SimWorld w(m, {});
  for (int i = 0; i < 3000; ++i) w.step({});
  // Static deflection of two springs in parallel: m g / (2 k).
  EXPECT_NEAR(w.com_m(SegmentIndex(0)).y(), -2 * 9.81 / 2e5, 2e-6);
  EXPECT_TRUE(w.contact_active(ContactIndex(0)));
  EXPECT_NEAR(w.angle_rad(SegmentIndex(0)), 0.0, 1e-9);
}

TEST(SimWorld, PassiveBipedKeepsJointLimits) {
  const auto model = load_model_file(STRIDER_MODELS_DIR "/test-biped.xml");
  ASSERT_TRUE(model.ok()) << to_string(model.errors());
  const CompiledModel& m = model.value();
  SimWorld w(m, {});
  const std::vector<double> zero(m.muscles.size(), 0.0);
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    w.step(zero);
    for (const Joint& j : m.joints) {
      double a = w.angle_rad(j.child) - w.angle_rad(j.parent);
      a = j.initial_angle_rad + std::remainder(a - j.initial_angle_rad, 2 * M_PI);
      worst = std::max({worst, j.lo_rad - a, a - j.hi_rad});
    }
  }
  // Soft stops (ERP 0.2) may overshoot slightly, not by a mirrored range.
  EXPECT_LT(worst, 0.05);
  EXPECT_TRUE(w.state_finite());
}

}  // namespace
}  // namespace strider::sim
