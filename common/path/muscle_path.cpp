#include "common/path/muscle_path.hpp"

#include <cmath>

namespace strider::path {

namespace {

// Counter-clockwise rotation by 90 degrees.
Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Below this arc angle the wrap is treated as a straight line (the tangent
// points coincide), as in the 2019 reference versions.
constexpr double kMinWrapAngleRad = 1e-10;

}  // namespace

PathGeometry straight(const Vec2& origin, const Vec2& insertion) {
  PathGeometry g;
  g.status = PathStatus::kStraight;
  const Vec2 delta = insertion - origin;
  g.length_m = delta.norm();
  if (g.length_m > 0) {
    g.origin_dir = delta / g.length_m;
    g.insertion_dir = -g.origin_dir;
  }
  return g;
}

PathGeometry cylinder_wrap(const Vec2& origin, const Vec2& insertion, const Vec2& centre,
                           double radius_m, int direction) {
  // Everything relative to the centre. With s = -1 the mirrored frame (axis
  // flipped) maps perp() to -perp(), so one set of formulas covers both
  // directions without mirroring the inputs.
  const double s = direction < 0 ? -1.0 : 1.0;
  const double r = radius_m;
  const double r2 = r * r;
  const Vec2 o = origin - centre;
  const Vec2 i = insertion - centre;
  const double d1_sq = o.squaredNorm();
  const double d2_sq = i.squaredNorm();
  if (d1_sq <= r2 || d2_sq <= r2) {
    PathGeometry g;
    g.status = PathStatus::kInvalid;
    return g;
  }
  // Tangent lengths l = sqrt(d^2 - r^2). The tangent point from the origin
  // lies at polar angle theta1 + s*phi1 with cos(phi1) = r/d1 and
  // sin(phi1) = l1/d1, i.e. T1 = (r/d1^2)(r o + s l1 perp(o)); the one for the
  // insertion at theta2 - s*phi2. This avoids atan2/acos per point.
  const double l1 = std::sqrt(d1_sq - r2);
  const double l2 = std::sqrt(d2_sq - r2);
  const Vec2 perp_o = perp(o);
  const Vec2 perp_i = perp(i);
  const Vec2 t1 = (r / d1_sq) * (r * o + (s * l1) * perp_o);
  const Vec2 t2 = (r / d2_sq) * (r * i - (s * l2) * perp_i);
  // Arc angle from T1 to T2 in the wrap direction. A negative signed cross
  // product means more than half a turn: one-sided wrap, go straight.
  const double sin_part = s * cross(t1, t2);
  if (sin_part < 0) return straight(origin, insertion);
  const double rho = std::atan2(sin_part, t1.dot(t2));
  if (rho < kMinWrapAngleRad) return straight(origin, insertion);

  PathGeometry g;
  g.status = PathStatus::kWrapped;
  g.length_m = l1 + r * rho + l2;
  g.wrap_angle_rad = rho;
  g.tangent_origin = centre + t1;
  g.tangent_insertion = centre + t2;
  // (T1 - o)/l1 and (T2 - i)/l2 in closed form (exactly unit length in exact
  // arithmetic, and no division by a tangent length that may be tiny).
  g.origin_dir = (s * r * perp_o - l1 * o) / d1_sq;
  g.insertion_dir = (-(s * r) * perp_i - l2 * i) / d2_sq;
  g.cylinder_dir = -(g.origin_dir + g.insertion_dir);
  return g;
}

}  // namespace strider::path
