#pragma once
// A model as the simulation checks hold it: lifted one leg length and at
// rest, its trunk fixed to the world, so the legs move clear of the ground;
// and its joint angles followed continuously past +-pi.
#include <cmath>
#include <numbers>
#include <vector>

#include "common/model/model.hpp"
#include "common/sim/sim_world.hpp"

namespace strider::builder::testing {

inline void lift_clear_at_rest(CompiledModel& m) {
  for (Segment& s : m.segments) {
    s.initial_com_m.y() += m.leg_length_m;  // feet clear of the ground
    s.initial_velocity_m_s.setZero();
    s.initial_angular_velocity_rad_s = 0;
  }
}

inline sim::WorldOptions trunk_held() {
  sim::WorldOptions options;
  options.hold_trunk = true;
  return options;
}

// Every joint's start angle, where following its angle begins.
inline std::vector<double> start_angles(const CompiledModel& m) {
  std::vector<double> q(m.joints.size());
  for (std::size_t j = 0; j < m.joints.size(); ++j) q[j] = m.joints[j].initial_angle_rad;
  return q;
}

// The angle of `jt` in `world` nearest `previous`: unwrapped, continuous.
inline double followed_angle(const sim::SimWorld& world, const Joint& jt, double previous) {
  const double now = world.angle_rad(jt.child) - world.angle_rad(jt.parent);
  return previous + std::remainder(now - previous, 2 * std::numbers::pi);
}

}  // namespace strider::builder::testing
