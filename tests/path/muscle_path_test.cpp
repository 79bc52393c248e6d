// Muscle path geometry: hand-computed wraps, a random sample checked against
// the polar-angle formulas of docs/physics.md section 3, and moment arms
// from finite differences of length against the moment of the forces.
#include "common/path/muscle_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/core/rng.hpp"

namespace strider::path {
namespace {

constexpr double kPi = std::numbers::pi;
const double kSqrt3 = std::sqrt(3.0);

void expect_vec_near(const Vec2& actual, const Vec2& expected, double tol) {
  EXPECT_NEAR(actual.x(), expected.x(), tol);
  EXPECT_NEAR(actual.y(), expected.y(), tol);
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

Vec2 polar(double radius, double angle_rad) {
  return Vec2(radius * std::cos(angle_rad), radius * std::sin(angle_rad));
}

TEST(Straight, LengthAndDirections) {
  const PathGeometry g = straight(Vec2(1, 2), Vec2(4, 6));
  EXPECT_EQ(g.status, PathStatus::kStraight);
  EXPECT_DOUBLE_EQ(g.length_m, 5.0);
  expect_vec_near(g.origin_dir, Vec2(0.6, 0.8), 1e-15);
  expect_vec_near(g.insertion_dir, Vec2(-0.6, -0.8), 1e-15);
  EXPECT_EQ(g.cylinder_dir, Vec2::Zero());
  expect_vec_near(g.origin_dir + g.insertion_dir + g.cylinder_dir, Vec2::Zero(), 1e-15);
  EXPECT_EQ(g.wrap_angle_rad, 0.0);
}

TEST(Straight, ZeroLengthHasNoDirection) {
  const PathGeometry g = straight(Vec2(1, 2), Vec2(1, 2));
  EXPECT_EQ(g.status, PathStatus::kStraight);
  EXPECT_EQ(g.length_m, 0.0);
  EXPECT_EQ(g.origin_dir, Vec2::Zero());
  EXPECT_EQ(g.insertion_dir, Vec2::Zero());
}

// O = (0, 2), I = (0, -2), unit cylinder at the centre. Tangent from O touches
// at 90 deg + 60 deg = 150 deg (cos 60 = r/d = 1/2), from I at -90 - 60 =
// 210 deg; arc 60 deg on the -x side; each tangent sqrt(4 - 1) = sqrt 3.
TEST(CylinderWrap, CounterClockwiseSymmetric) {
  const PathGeometry g = cylinder_wrap(Vec2(0, 2), Vec2(0, -2), Vec2(0, 0), 1.0, +1);
  ASSERT_EQ(g.status, PathStatus::kWrapped);
  EXPECT_NEAR(g.length_m, 2 * kSqrt3 + kPi / 3, 1e-14);
  EXPECT_NEAR(g.wrap_angle_rad, kPi / 3, 1e-15);
  expect_vec_near(g.tangent_origin, Vec2(-kSqrt3 / 2, 0.5), 1e-15);
  expect_vec_near(g.tangent_insertion, Vec2(-kSqrt3 / 2, -0.5), 1e-15);
  // (T1 - O)/sqrt3 = (-sqrt3/2, -3/2)/sqrt3.
  expect_vec_near(g.origin_dir, Vec2(-0.5, -kSqrt3 / 2), 1e-15);
  expect_vec_near(g.insertion_dir, Vec2(-0.5, kSqrt3 / 2), 1e-15);
  expect_vec_near(g.cylinder_dir, Vec2(1, 0), 1e-15);
}

TEST(CylinderWrap, ClockwiseIsTheMirror) {
  const PathGeometry g = cylinder_wrap(Vec2(0, 2), Vec2(0, -2), Vec2(0, 0), 1.0, -1);
  ASSERT_EQ(g.status, PathStatus::kWrapped);
  EXPECT_NEAR(g.length_m, 2 * kSqrt3 + kPi / 3, 1e-14);
  expect_vec_near(g.tangent_origin, Vec2(kSqrt3 / 2, 0.5), 1e-15);
  expect_vec_near(g.tangent_insertion, Vec2(kSqrt3 / 2, -0.5), 1e-15);
  expect_vec_near(g.origin_dir, Vec2(0.5, -kSqrt3 / 2), 1e-15);
  expect_vec_near(g.insertion_dir, Vec2(0.5, kSqrt3 / 2), 1e-15);
  expect_vec_near(g.cylinder_dir, Vec2(-1, 0), 1e-15);
}

// The same shape scaled by r = 0.25 and moved to centre (10, -5).
TEST(CylinderWrap, TranslatedAndScaled) {
  const Vec2 c(10, -5);
  const double r = 0.25;
  const PathGeometry g = cylinder_wrap(c + Vec2(0, 2 * r), c + Vec2(0, -2 * r), c, r, +1);
  ASSERT_EQ(g.status, PathStatus::kWrapped);
  EXPECT_NEAR(g.length_m, r * (2 * kSqrt3 + kPi / 3), 1e-13);
  expect_vec_near(g.tangent_origin, c + r * Vec2(-kSqrt3 / 2, 0.5), 1e-13);
  expect_vec_near(g.tangent_insertion, c + r * Vec2(-kSqrt3 / 2, -0.5), 1e-13);
  expect_vec_near(g.cylinder_dir, Vec2(1, 0), 1e-13);
}

// O = (0, 2): T1 at 150 deg. I = (2, 0): T2 at 0 - 60 = -60 deg, so the
// counter-clockwise arc is 150 deg = 5 pi / 6, under the cylinder.
TEST(CylinderWrap, AsymmetricFiveSixthsPi) {
  const PathGeometry g = cylinder_wrap(Vec2(0, 2), Vec2(2, 0), Vec2(0, 0), 1.0, +1);
  ASSERT_EQ(g.status, PathStatus::kWrapped);
  EXPECT_NEAR(g.wrap_angle_rad, 5 * kPi / 6, 1e-14);
  EXPECT_NEAR(g.length_m, 2 * kSqrt3 + 5 * kPi / 6, 1e-14);
  expect_vec_near(g.tangent_origin, Vec2(-kSqrt3 / 2, 0.5), 1e-15);
  expect_vec_near(g.tangent_insertion, Vec2(0.5, -kSqrt3 / 2), 1e-15);
  // (T2 - I)/sqrt3 = (-3/2, -sqrt3/2)/sqrt3.
  expect_vec_near(g.insertion_dir, Vec2(-kSqrt3 / 2, -0.5), 1e-15);
  expect_vec_near(g.cylinder_dir, Vec2(0.5 + kSqrt3 / 2, kSqrt3 / 2 + 0.5), 1e-15);
}

// Mirror image in x of the case above with the axis flipped.
TEST(CylinderWrap, AsymmetricFiveSixthsPiClockwise) {
  const PathGeometry g = cylinder_wrap(Vec2(0, 2), Vec2(-2, 0), Vec2(0, 0), 1.0, -1);
  ASSERT_EQ(g.status, PathStatus::kWrapped);
  EXPECT_NEAR(g.wrap_angle_rad, 5 * kPi / 6, 1e-14);
  EXPECT_NEAR(g.length_m, 2 * kSqrt3 + 5 * kPi / 6, 1e-14);
  expect_vec_near(g.tangent_origin, Vec2(kSqrt3 / 2, 0.5), 1e-15);
  expect_vec_near(g.tangent_insertion, Vec2(-0.5, -kSqrt3 / 2), 1e-15);
}

// Clockwise from O = (0, 2) to I = (2, 0): T1 at 90 - 60 = 30 deg, T2 at
// 0 + 60 = 60 deg, i.e. 330 deg clockwise: more than half a turn, straight.
TEST(CylinderWrap, MoreThanHalfTurnClockwiseIsStraight) {
  const PathGeometry g = cylinder_wrap(Vec2(0, 2), Vec2(2, 0), Vec2(0, 0), 1.0, -1);
  EXPECT_EQ(g.status, PathStatus::kStraight);
  EXPECT_NEAR(g.length_m, 2 * std::sqrt(2.0), 1e-15);
  expect_vec_near(g.origin_dir, Vec2(1, -1) / std::sqrt(2.0), 1e-15);
  expect_vec_near(g.insertion_dir, Vec2(-1, 1) / std::sqrt(2.0), 1e-15);
  EXPECT_EQ(g.cylinder_dir, Vec2::Zero());
}

// I = (sqrt2, sqrt2): T2 at 45 - 60 = -15 deg, arc from 150 deg is 195 deg.
TEST(CylinderWrap, MoreThanHalfTurnCounterClockwiseIsStraight) {
  const double s2 = std::sqrt(2.0);
  const PathGeometry g = cylinder_wrap(Vec2(0, 2), Vec2(s2, s2), Vec2(0, 0), 1.0, +1);
  EXPECT_EQ(g.status, PathStatus::kStraight);
  EXPECT_NEAR(g.length_m, std::sqrt(8 - 4 * s2), 1e-15);
  EXPECT_EQ(g.cylinder_dir, Vec2::Zero());
}

// One-sided: the straight line may cut through the cylinder. d = 2/sqrt3 so
// phi = 30 deg. O at polar angle 0, I at 270 deg: counter-clockwise T1 at
// 30 deg, T2 at 240 deg, arc 210 deg > 180 deg: straight, although the line
// passes 2/sqrt3/sqrt2 = 0.816 < r from the centre. Clockwise: T1 at -30 deg,
// T2 at 300 deg, arc 30 deg; tangents sqrt(4/3 - 1) = 1/sqrt3 each.
TEST(CylinderWrap, OneSidedStraightLineThroughCylinder) {
  const double d = 2 / kSqrt3;
  const Vec2 o(d, 0), i(0, -d);
  const PathGeometry ccw = cylinder_wrap(o, i, Vec2(0, 0), 1.0, +1);
  EXPECT_EQ(ccw.status, PathStatus::kStraight);
  EXPECT_NEAR(ccw.length_m, std::sqrt(8.0 / 3.0), 1e-15);
  const PathGeometry cw = cylinder_wrap(o, i, Vec2(0, 0), 1.0, -1);
  ASSERT_EQ(cw.status, PathStatus::kWrapped);
  EXPECT_NEAR(cw.wrap_angle_rad, kPi / 6, 1e-14);
  EXPECT_NEAR(cw.length_m, 2 / kSqrt3 + kPi / 6, 1e-14);
  expect_vec_near(cw.tangent_origin, Vec2(kSqrt3 / 2, -0.5), 1e-15);
  expect_vec_near(cw.tangent_insertion, Vec2(0.5, -kSqrt3 / 2), 1e-15);
}

// Near half a turn: I at radius 2 and polar angle 30 deg + delta gives
// T2 at 330 deg + delta, arc pi + delta. Straight chord between the polar
// angles 90 deg and 30 deg + delta: 4 sin(pi/6 - delta/2).
TEST(CylinderWrap, HalfTurnThreshold) {
  const Vec2 o(0, 2);
  const double delta = 0.01;
  const PathGeometry below = cylinder_wrap(o, polar(2, kPi / 6 - delta), Vec2(0, 0), 1.0, +1);
  ASSERT_EQ(below.status, PathStatus::kWrapped);
  EXPECT_NEAR(below.wrap_angle_rad, kPi - delta, 1e-14);
  EXPECT_NEAR(below.length_m, 2 * kSqrt3 + kPi - delta, 1e-14);
  const PathGeometry above = cylinder_wrap(o, polar(2, kPi / 6 + delta), Vec2(0, 0), 1.0, +1);
  EXPECT_EQ(above.status, PathStatus::kStraight);
  EXPECT_NEAR(above.length_m, 4 * std::sin(kPi / 6 - delta / 2), 1e-14);
}

// Near zero: I at radius 2 and polar angle 210 deg + delta gives T2 at
// 150 deg + delta = T1 + delta. delta = 0 is the common tangent line.
TEST(CylinderWrap, TinyWrapIsStraight) {
  const Vec2 o(0, 2);
  for (const double delta : {0.0, 1e-12, -1e-12, -1e-8}) {
    SCOPED_TRACE(delta);
    const PathGeometry g = cylinder_wrap(o, polar(2, 7 * kPi / 6 + delta), Vec2(0, 0), 1.0, +1);
    EXPECT_EQ(g.status, PathStatus::kStraight);
    // Chord between polar angles 90 deg and 210 deg + delta.
    EXPECT_NEAR(g.length_m, 4 * std::sin(kPi / 3 + delta / 2), 1e-14);
    EXPECT_EQ(g.cylinder_dir, Vec2::Zero());
  }
  const PathGeometry g = cylinder_wrap(o, polar(2, 7 * kPi / 6 + 1e-8), Vec2(0, 0), 1.0, +1);
  ASSERT_EQ(g.status, PathStatus::kWrapped);
  EXPECT_NEAR(g.wrap_angle_rad, 1e-8, 1e-15);
  EXPECT_NEAR(g.length_m, 2 * kSqrt3 + 1e-8, 1e-14);
}

TEST(CylinderWrap, InsideOrOnTheCylinderIsInvalid) {
  const Vec2 c(0.5, 0.5);
  for (const int direction : {+1, -1}) {
    SCOPED_TRACE(direction);
    const PathGeometry origin_inside =
        cylinder_wrap(c + Vec2(0, 0.5), c + Vec2(0, -2), c, 1.0, direction);
    EXPECT_EQ(origin_inside.status, PathStatus::kInvalid);
    EXPECT_EQ(origin_inside.length_m, 0.0);
    EXPECT_EQ(origin_inside.origin_dir, Vec2::Zero());
    EXPECT_EQ(origin_inside.insertion_dir, Vec2::Zero());
    EXPECT_EQ(origin_inside.cylinder_dir, Vec2::Zero());
    EXPECT_EQ(cylinder_wrap(c + Vec2(0, 2), c + Vec2(0.3, -0.2), c, 1.0, direction).status,
              PathStatus::kInvalid);
    // Exactly on the surface counts as inside (d <= r).
    EXPECT_EQ(cylinder_wrap(c + Vec2(0, 2), c + Vec2(1, 0), c, 1.0, direction).status,
              PathStatus::kInvalid);
    EXPECT_EQ(cylinder_wrap(c + Vec2(0, -1), c + Vec2(0, 2), c, 1.0, direction).status,
              PathStatus::kInvalid);
  }
}

// The planar part of docs/physics.md section 3 written with polar angles
// (atan2/acos), the clockwise case by mirroring y: an independent check of
// the closed-form tangent points used in cylinder_wrap.
struct PolarReference {
  double rho = 0;  // reduced into [0, 2 pi)
  double length_m = 0;
  Vec2 t1, t2;
};

PolarReference polar_reference(Vec2 o, Vec2 i, const Vec2& c, double r, int direction) {
  o -= c;
  i -= c;
  if (direction < 0) {
    o.y() = -o.y();
    i.y() = -i.y();
  }
  const double d1 = o.norm(), d2 = i.norm();
  const double a1 = std::atan2(o.y(), o.x()) + std::acos(r / d1);
  const double a2 = std::atan2(i.y(), i.x()) - std::acos(r / d2);
  PolarReference ref;
  ref.rho = std::fmod(a2 - a1, 2 * kPi);
  if (ref.rho < 0) ref.rho += 2 * kPi;
  ref.t1 = polar(r, a1);
  ref.t2 = polar(r, a2);
  if (direction < 0) {
    ref.t1.y() = -ref.t1.y();
    ref.t2.y() = -ref.t2.y();
  }
  ref.t1 += c;
  ref.t2 += c;
  ref.length_m = std::sqrt(d1 * d1 - r * r) + std::sqrt(d2 * d2 - r * r) + r * ref.rho;
  return ref;
}

TEST(CylinderWrap, RandomSampleForcesBalanceAndMatchPolarFormulas) {
  Rng rng(20240611);
  int wrapped = 0, straight_count = 0, invalid = 0;
  for (int n = 0; n < 10000; ++n) {
    const Vec2 c(rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double r = rng.uniform(0.01, 0.5);
    // Distances from 0.8 r (some inside) to 5 r; a few almost on the surface.
    const double f1 = n % 50 == 0 ? 1 + 1e-9 : rng.uniform(0.8, 5.0);
    const double f2 = rng.uniform(0.8, 5.0);
    const Vec2 o = c + polar(f1 * r, rng.uniform(0, 2 * kPi));
    const Vec2 i = c + polar(f2 * r, rng.uniform(0, 2 * kPi));
    const int direction = rng.below(2) == 0 ? +1 : -1;
    const PathGeometry g = cylinder_wrap(o, i, c, r, direction);
    if (f1 <= 1 || f2 <= 1) {
      EXPECT_EQ(g.status, PathStatus::kInvalid);
      ++invalid;
      continue;
    }
    const PolarReference ref = polar_reference(o, i, c, r, direction);
    // An end 1e-9 r from the surface makes acos(r/d) (and the tangent point
    // itself) ill-conditioned: rounding of d is amplified by 1/sqrt(2e-9).
    const double tol = f1 < 1.001 ? 1e-10 : 1e-12;
    // Forces balance in every case.
    const Vec2 sum = g.origin_dir + g.insertion_dir + g.cylinder_dir;
    ASSERT_LT(sum.norm(), 1e-14) << "sample " << n;
    EXPECT_NEAR(g.origin_dir.norm(), 1.0, 1e-14);
    EXPECT_NEAR(g.insertion_dir.norm(), 1.0, 1e-14);
    // No path from O to I is shorter than the straight line.
    EXPECT_GE(g.length_m, (i - o).norm() * (1 - 1e-14));
    // Skip status checks within rounding of the two thresholds.
    const bool near_threshold = std::abs(ref.rho - kPi) < 1e-9 || ref.rho < 1e-9 ||
                                ref.rho > 2 * kPi - 1e-9;
    if (g.status == PathStatus::kWrapped) {
      ++wrapped;
      if (!near_threshold) {
        ASSERT_LE(ref.rho, kPi) << "sample " << n;
      }
      EXPECT_NEAR(g.wrap_angle_rad, ref.rho, tol);
      EXPECT_NEAR(g.length_m, ref.length_m, tol);
      expect_vec_near(g.tangent_origin, ref.t1, tol);
      expect_vec_near(g.tangent_insertion, ref.t2, tol);
      // Tangent segments are perpendicular to the radius and the forces
      // point from each end to its tangent point.
      EXPECT_NEAR((g.tangent_origin - c).norm(), r, 1e-14);
      EXPECT_NEAR((g.tangent_origin - o).dot(g.tangent_origin - c), 0.0, 1e-14);
      EXPECT_NEAR((g.tangent_insertion - i).dot(g.tangent_insertion - c), 0.0, 1e-14);
      const Vec2 to_t1 = g.tangent_origin - o;
      const Vec2 to_t2 = g.tangent_insertion - i;
      EXPECT_NEAR(cross(g.origin_dir, to_t1), 0.0, 1e-13);
      EXPECT_GT(g.origin_dir.dot(to_t1), 0.0);
      EXPECT_NEAR(cross(g.insertion_dir, to_t2), 0.0, 1e-13);
      EXPECT_GT(g.insertion_dir.dot(to_t2), 0.0);
    } else {
      ASSERT_EQ(g.status, PathStatus::kStraight) << "sample " << n;
      ++straight_count;
      if (!near_threshold) {
        ASSERT_GT(ref.rho, kPi) << "sample " << n;
      }
      EXPECT_NEAR(g.length_m, (i - o).norm(), 1e-15);
      EXPECT_EQ(g.cylinder_dir, Vec2::Zero());
    }
  }
  // The sample must exercise all three outcomes substantially.
  EXPECT_GT(wrapped, 2000);
  EXPECT_GT(straight_count, 2000);
  EXPECT_GT(invalid, 500);
}

// Moment arms. A hinge at J; the parent body is fixed, the child body rotates
// about J by theta (counter-clockwise positive). Each of origin, insertion
// and cylinder centre sits on the parent or on the child.
struct Hinge {
  Vec2 joint;
  Vec2 origin;     // position at theta = 0
  Vec2 insertion;  // position at theta = 0
  Vec2 centre;     // position at theta = 0
  double radius_m = 0;  // 0: straight path, no cylinder
  int direction = +1;
  bool origin_on_child = false;
  bool insertion_on_child = true;
  bool centre_on_child = false;

  Vec2 place(const Vec2& p, bool on_child, double theta) const {
    if (!on_child) return p;
    const double c = std::cos(theta), s = std::sin(theta);
    const Vec2 q = p - joint;
    return joint + Vec2(c * q.x() - s * q.y(), s * q.x() + c * q.y());
  }
  PathGeometry path(double theta) const {
    const Vec2 o = place(origin, origin_on_child, theta);
    const Vec2 i = place(insertion, insertion_on_child, theta);
    if (radius_m == 0) return straight(o, i);
    return cylinder_wrap(o, i, place(centre, centre_on_child, theta), radius_m, direction);
  }
  // Moment about J of the forces (per unit tension) acting on the child.
  double child_moment(double theta) const {
    const PathGeometry g = path(theta);
    double m = 0;
    if (origin_on_child) m += cross(place(origin, true, theta) - joint, g.origin_dir);
    if (insertion_on_child) m += cross(place(insertion, true, theta) - joint, g.insertion_dir);
    if (radius_m > 0 && centre_on_child)
      m += cross(place(centre, true, theta) - joint, g.cylinder_dir);
    return m;
  }
};

// Virtual work: the power delivered by the tension, -T dL/dt, equals
// moment * dtheta/dt, so the moment arm is -dL/dtheta.
void expect_moment_arm_matches(const Hinge& h, double theta, PathStatus expected) {
  constexpr double kStep = 1e-5;
  ASSERT_EQ(h.path(theta).status, expected);
  ASSERT_EQ(h.path(theta - kStep).status, expected);
  ASSERT_EQ(h.path(theta + kStep).status, expected);
  const double fd =
      -(h.path(theta + kStep).length_m - h.path(theta - kStep).length_m) / (2 * kStep);
  const double moment = h.child_moment(theta);
  EXPECT_NEAR(fd, moment, 1e-6 * std::abs(moment)) << "theta " << theta;
}

// A knee-like hinge at (0.1, 0.2): origin above on the thigh, insertion below
// on the shank; a front path wraps clockwise (-1), a back path counter-
// clockwise (+1), around a cylinder at the joint or offset on the shank.
Hinge front_knee() {
  Hinge h;
  h.joint = Vec2(0.1, 0.2);
  h.origin = h.joint + Vec2(0.05, 0.3);
  h.insertion = h.joint + Vec2(0.02, -0.12);
  h.centre = h.joint;
  h.radius_m = 0.05;
  h.direction = -1;
  return h;
}

Hinge back_knee() {
  Hinge h = front_knee();
  h.origin = h.joint + Vec2(-0.05, 0.3);
  h.insertion = h.joint + Vec2(-0.02, -0.12);
  h.direction = +1;
  return h;
}

TEST(MomentArm, StraightPath) {
  Hinge h = front_knee();
  h.radius_m = 0;
  for (const double theta : {-0.8, -0.2, 0.3, 1.0}) {
    expect_moment_arm_matches(h, theta, PathStatus::kStraight);
  }
  // Kept straight by the one-sided rule although the line cuts the cylinder
  // (the OneSidedStraightLineThroughCylinder geometry scaled to r = 0.05).
  Hinge one_sided;
  one_sided.joint = Vec2(0.1, 0.2);
  one_sided.centre = one_sided.joint;
  one_sided.radius_m = 0.05;
  one_sided.origin = one_sided.joint + Vec2(0.1 / kSqrt3, 0);
  one_sided.insertion = one_sided.joint + Vec2(0, -0.1 / kSqrt3);
  one_sided.direction = +1;
  for (const double theta : {-0.2, 0.1}) {
    expect_moment_arm_matches(one_sided, theta, PathStatus::kStraight);
  }
  // The other way round it wraps.
  one_sided.direction = -1;
  for (const double theta : {-0.2, 0.1}) {
    expect_moment_arm_matches(one_sided, theta, PathStatus::kWrapped);
  }
}

TEST(MomentArm, WrappedCylinderOnParent) {
  for (const Hinge& h : {front_knee(), back_knee()}) {
    SCOPED_TRACE(h.direction);
    // The front path wraps more as the shank turns clockwise, the mirrored
    // back path as it turns counter-clockwise.
    for (const double theta : {-1.0, -0.5, 0.1}) {
      expect_moment_arm_matches(h, -h.direction * theta, PathStatus::kWrapped);
    }
  }
}

TEST(MomentArm, WrappedCylinderOnChild) {
  for (Hinge h : {front_knee(), back_knee()}) {
    SCOPED_TRACE(h.direction);
    h.centre_on_child = true;
    h.centre = h.joint + Vec2(0.02 * -h.direction, -0.03);
    // The front path wraps more as the shank turns clockwise, the mirrored
    // back path as it turns counter-clockwise.
    for (const double theta : {-1.0, -0.5, 0.1}) {
      expect_moment_arm_matches(h, -h.direction * theta, PathStatus::kWrapped);
    }
  }
}

// Random hinges with every placement of origin, insertion and cylinder on the
// parent or the child; samples near a status change or with a negligible
// moment arm are skipped, and enough must remain.
TEST(MomentArm, RandomPlacements) {
  Rng rng(77);
  int checked_wrapped = 0, checked_straight = 0;
  for (int n = 0; n < 2000; ++n) {
    Hinge h;
    h.joint = Vec2(rng.uniform(-1, 1), rng.uniform(-1, 1));
    h.centre = h.joint + Vec2(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
    h.radius_m = rng.uniform(0.01, 0.05);
    h.origin = h.centre + polar(rng.uniform(1.2, 8) * h.radius_m, rng.uniform(0, 2 * kPi));
    h.insertion = h.centre + polar(rng.uniform(1.2, 8) * h.radius_m, rng.uniform(0, 2 * kPi));
    h.direction = rng.below(2) == 0 ? +1 : -1;
    const std::uint64_t placement = rng.below(8);
    h.origin_on_child = (placement & 1) != 0;
    h.insertion_on_child = (placement & 2) != 0;
    h.centre_on_child = (placement & 4) != 0;
    const double theta = rng.uniform(-0.5, 0.5);
    const PathStatus status = h.path(theta).status;
    if (status == PathStatus::kInvalid) continue;
    bool stable = true;
    for (const double dt : {-1e-3, 1e-3}) stable = stable && h.path(theta + dt).status == status;
    if (!stable) continue;
    if (std::abs(h.child_moment(theta)) < 1e-3 * h.radius_m) continue;
    SCOPED_TRACE(n);
    expect_moment_arm_matches(h, theta, status);
    (status == PathStatus::kWrapped ? checked_wrapped : checked_straight)++;
  }
  EXPECT_GT(checked_wrapped, 300);
  EXPECT_GT(checked_straight, 100);
}

}  // namespace
}  // namespace strider::path
