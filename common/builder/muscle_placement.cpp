#include "common/builder/muscle_placement.hpp"

#include <cmath>
#include <numbers>

namespace strider::builder {
namespace {

Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }

Vec2 to_local(const Vec2& world, const Vec2& origin, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  const Vec2 d = world - origin;
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

Vec2 rotate(const Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

}  // namespace

std::optional<PlacedMuscle> place_straight(const JointPose& pose, double rest_length_m,
                                           double moment_arm_m, int required_sign) {
  const Vec2 d = -pose.toward_parent.normalized();
  const Vec2 n = -required_sign * perp(d);
  const Vec2 q = pose.joint_m + moment_arm_m * n;
  const Vec2 p = q - rest_length_m * d;
  PlacedMuscle out;
  out.origin_local_m = to_local(p, pose.parent_origin_m, pose.parent_angle_rad);
  out.insertion_local_m = to_local(q, pose.joint_m, pose.child_angle_rad);
  return out;
}

std::optional<PlacedMuscle> place_wrapped(const JointPose& pose, double rest_length_m,
                                          double moment_arm_m, double wrap_angle_rad,
                                          int required_sign, double parent_share) {
  if (!(wrap_angle_rad > 0 && wrap_angle_rad < std::numbers::pi)) return std::nullopt;
  const double straight_m = rest_length_m - moment_arm_m * wrap_angle_rad;
  if (!(straight_m > 0)) return std::nullopt;
  const Vec2 w = (pose.along_child - pose.toward_parent).normalized();
  const Vec2 n = -required_sign * perp(w);
  // Moving along the path from origin to insertion goes round the cylinder in
  // the sense `dir` (+1 ccw); dL/dq = dir * r, so dir = required_sign.
  const int dir = required_sign;
  const Vec2 u1 = rotate(n, -dir * wrap_angle_rad / 2.0);  // radial unit at the origin-side tangent point
  const Vec2 u2 = rotate(n, dir * wrap_angle_rad / 2.0);
  const Vec2 t1 = pose.joint_m + moment_arm_m * u1;
  const Vec2 t2 = pose.joint_m + moment_arm_m * u2;
  const Vec2 p = t1 - dir * parent_share * straight_m * perp(u1);
  const Vec2 q = t2 + dir * (1.0 - parent_share) * straight_m * perp(u2);
  PlacedMuscle out;
  out.origin_local_m = to_local(p, pose.parent_origin_m, pose.parent_angle_rad);
  out.insertion_local_m = to_local(q, pose.joint_m, pose.child_angle_rad);
  out.wrapped = true;
  out.wrap_radius_m = moment_arm_m;
  out.direction = dir;
  return out;
}

}  // namespace strider::builder
