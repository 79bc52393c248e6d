#pragma once
// Joint torques of a loaded model in its start pose, computed through the
// real path (strider::path) and muscle-tendon (strider::muscle) code: each
// one-joint muscle's path length and moment arm dL/dq with the child segment
// turned about the joint, and its isometric tension from the start-up solve.
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/model/model.hpp"
#include "common/muscle/muscle_tendon.hpp"
#include "common/path/muscle_path.hpp"
#include "tests/builder/committed_model.hpp"

namespace strider::builder::testing {

// Each leg's joints, as muscle groups name them ("knee_flexor").
inline const char* const kJoints[3] = {"hip", "knee", "ankle"};

// The muscle of `group` (e.g. "knee_flexor") on `side`; throws (a test
// failure) if the model has none.
inline const Muscle& find_muscle(const CompiledModel& m, const std::string& group, Side side) {
  for (const Muscle& mu : m.muscles) {
    if (mu.group == group && mu.side == side) return mu;
  }
  throw std::runtime_error(m.name + ": no muscle " + group);
}

// A joint's extensor and flexor on `side`.
struct JointMuscles {
  const Muscle& extensor;
  const Muscle& flexor;
};
inline JointMuscles joint_muscles(const CompiledModel& m, const std::string& joint, Side side) {
  return {find_muscle(m, joint + "_extensor", side), find_muscle(m, joint + "_flexor", side)};
}

inline Vec2 rotate_vec(const Vec2& v, double a) {
  return {std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y()};
}

// World position of a point in a segment's frame in the initial pose, with
// the segment optionally turned by `turn_rad` about `pivot`.
inline Vec2 world_point(const Segment& s, const Vec2& local, double turn_rad = 0,
                        const Vec2& pivot = Vec2::Zero()) {
  const Vec2 p = s.initial_com_m + rotate_vec(local - s.com_m, s.initial_angle_rad);
  return pivot + rotate_vec(p - pivot, turn_rad);
}

// Path length with the insertion segment (the child) turned by turn_rad
// about its proximal end, the joint.
inline double path_length(const CompiledModel& m, const Muscle& mu, double turn_rad,
                          path::PathStatus* status = nullptr) {
  const Segment& child = m.segment(mu.insertion.segment);
  const Vec2 joint = world_point(child, Vec2::Zero());
  const Vec2 o = world_point(m.segment(mu.origin.segment), mu.origin.point_m);
  const Vec2 i = world_point(child, mu.insertion.point_m, turn_rad, joint);
  path::PathGeometry g;
  if (mu.wrap) {
    const Vec2 c = world_point(m.segment(mu.wrap->segment), mu.wrap->centre_m, turn_rad, joint);
    g = path::cylinder_wrap(o, i, c, mu.wrap->radius_m, mu.wrap->direction);
  } else {
    g = path::straight(o, i);
  }
  if (status) *status = g.status;
  return g.length_m;
}

// dL/dq (m/rad) in the start pose: the signed moment arm.
inline double moment_arm_m(const CompiledModel& m, const Muscle& mu) {
  const double d = 1e-6;
  return (path_length(m, mu, d) - path_length(m, mu, -d)) / (2 * d);
}

inline muscle::MuscleParams params_of(const Muscle& mu) {
  return muscle::make_params(mu.fmax_n, mu.fibre_length_m, mu.tendon_length_m, mu.vmax_fibre_lengths_per_s,
                             mu.serial_strain_at_fmax, mu.parallel_strain_at_fmax, mu.curvature_k);
}

// Isometric tension (N) in the start pose at the given activation.
inline double tension_n(const CompiledModel& m, const Muscle& mu, double activation) {
  return muscle::initial_state(params_of(mu), path_length(m, mu, 0), activation).tension_n;
}

// Torque (N m) the muscle puts on its joint in the direction of increasing
// joint angle: tension pulls towards a shorter path.
inline double joint_torque_n_m(const CompiledModel& m, const Muscle& mu, double activation) {
  return -tension_n(m, mu, activation) * moment_arm_m(m, mu);
}

}  // namespace strider::builder::testing
