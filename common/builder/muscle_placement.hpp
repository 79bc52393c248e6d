#pragma once
// Attachment points for a one-joint muscle, placed so that in the given pose
// the muscle-tendon unit has exactly its rest length (fibre + tendon) and its
// moment arm about the joint is the target (docs/method.md "Paths").
//
// Construction (world frame, joint J, s = required sign of dL/dq where q is
// the joint angle, perp = rotation by +90 degrees):
// - Straight: the line of action runs parallel to `toward_parent` (from the
//   origin towards the joint) at distance r from J, on the side
//   n = -s perp(d), d = -toward_parent. The insertion is a lever on the
//   child at the foot of the perpendicular, Q = J + r n, and the origin lies
//   the whole rest length up the line, P = Q - L_rest d. The moment arm is r
//   in this pose and falls off as about r cos(rotation): the line cannot
//   cross the joint centre within a quarter turn either way (a line with
//   both ends far from the joint would cross it after about 4 r / L_rest).
// - Wrapped: a cylinder of radius r centred on J (fixed to the child); with
//   w = unit(along_child - toward_parent) and n = -s perp(w), the path leaves
//   the cylinder through tangent points at +-rho/2 about n, so the mid-stance
//   wrap angle is rho and the moment arm is r while wrapped. Tangent lengths
//   l1 + l2 = L_rest - r rho, split between parent and child by
//   `parent_share` (0..1).
#include <optional>

#include <Eigen/Core>

namespace strider::builder {

using Vec2 = Eigen::Vector2d;

struct JointPose {
  Vec2 joint_m = Vec2::Zero();     // world
  Vec2 parent_origin_m = Vec2::Zero();
  double parent_angle_rad = 0;
  double child_angle_rad = 0;       // child origin is the joint
  Vec2 toward_parent = Vec2::Zero();  // unit, world: from the joint towards the origin side
  Vec2 along_child = Vec2::Zero();    // unit, world
};

struct PlacedMuscle {
  Vec2 origin_local_m = Vec2::Zero();     // parent frame
  Vec2 insertion_local_m = Vec2::Zero();  // child frame
  bool wrapped = false;
  double wrap_radius_m = 0;  // cylinder centred on the child's origin
  int direction = +1;        // +1 ccw, -1 cw (model-format.md "wrap")
};

// Preconditions: rest_length_m > 0, moment_arm_m > 0, required_sign = +-1,
// 0 < parent_share < 1 (wrapped). place_wrapped returns nothing if a wrapped path cannot be this
// short (rest_length_m <= moment_arm_m * wrap_angle_rad) or the wrap angle is
// not in (0, pi).
std::optional<PlacedMuscle> place_straight(const JointPose& pose, double rest_length_m,
                                           double moment_arm_m, int required_sign);
std::optional<PlacedMuscle> place_wrapped(const JointPose& pose, double rest_length_m,
                                          double moment_arm_m, double wrap_angle_rad,
                                          int required_sign, double parent_share);

}  // namespace strider::builder
