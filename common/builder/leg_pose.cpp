#include "common/builder/leg_pose.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace strider::builder {
namespace {

Vec2 dir(double angle_rad) { return {std::cos(angle_rad), std::sin(angle_rad)}; }

double wrap_angle(double a) {
  const double two_pi = 2.0 * std::numbers::pi;
  while (a > std::numbers::pi) a -= two_pi;
  while (a <= -std::numbers::pi) a += two_pi;
  return a;
}

// Flexion raises the hip and ankle angles and lowers the knee's.
LegAngles swing_of(const LegAngles& support, const SwingFlexion& flexion) {
  return {wrap_angle(support.hip_rad + flexion.hip_rad), support.knee_rad - flexion.knee_rad,
          support.ankle_rad + flexion.ankle_rad};
}

// Toe x minus whole-body centre-of-mass x, and the support leg's points.
double balance(const PoseBody& body, const LegAngles& support, const LegAngles& swing) {
  const LegPoints a = pose_leg(body, support, Vec2::Zero());
  const LegPoints b = pose_leg(body, swing, Vec2::Zero());
  const double total = body.trunk_mass_kg + 2.0 * (body.mass_kg[0] + body.mass_kg[1] + body.mass_kg[2]);
  const Vec2 com = (body.trunk_mass_kg * body.trunk_com_from_hip_m + a.mass_moment_kg_m + b.mass_moment_kg_m) / total;
  return a.toe.x() - com.x();
}

}  // namespace

LegPoints pose_leg(const PoseBody& body, const LegAngles& angles, const Vec2& hip) {
  LegPoints p;
  p.hip = hip;
  p.segment_angle_rad[0] = body.trunk_angle_rad + angles.hip_rad;
  p.segment_angle_rad[1] = p.segment_angle_rad[0] + angles.knee_rad;
  p.segment_angle_rad[2] = p.segment_angle_rad[1] + angles.ankle_rad;
  const std::array<Vec2, 3> d{dir(p.segment_angle_rad[0]), dir(p.segment_angle_rad[1]), dir(p.segment_angle_rad[2])};
  p.knee = p.hip + body.length_m[0] * d[0];
  p.ankle = p.knee + body.length_m[1] * d[1];
  p.toe = p.ankle + body.length_m[2] * d[2];
  const std::array<Vec2, 3> start{p.hip, p.knee, p.ankle};
  for (int i = 0; i < 3; ++i) {
    p.mass_moment_kg_m += body.mass_kg[i] * (start[i] + body.com_fraction[i] * body.length_m[i] * d[i]);
  }
  return p;
}

std::optional<MidStance> solve_mid_stance(const PoseBody& body, double knee_rad, double ankle_rad,
                                          const SwingFlexion& swing_flexion) {
  // Scan the thigh's world angle from well behind to well in front of the
  // vertical; the first crossing where the toe passes forward of the centre
  // of mass with the toe the support leg's lowest point is mid-stance.
  const double down = -std::numbers::pi / 2.0;
  const int n = 560;
  const double span = 1.4;
  auto angles_at = [&](double thigh_world) {
    return LegAngles{wrap_angle(thigh_world - body.trunk_angle_rad), knee_rad, ankle_rad};
  };
  auto f = [&](double thigh_world) {
    const LegAngles s = angles_at(thigh_world);
    return balance(body, s, swing_of(s, swing_flexion));
  };
  for (int i = 0; i < n; ++i) {
    double lo = down - span + 2.0 * span * i / n;
    double hi = down - span + 2.0 * span * (i + 1) / n;
    double flo = f(lo), fhi = f(hi);
    if (!(flo < 0 && fhi >= 0)) continue;
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (f(mid) < 0) lo = mid; else hi = mid;
    }
    MidStance out;
    out.support = angles_at(0.5 * (lo + hi));
    out.swing = swing_of(out.support, swing_flexion);
    const LegPoints a = pose_leg(body, out.support, Vec2::Zero());
    if (!(a.knee.y() > a.toe.y() && a.ankle.y() > a.toe.y() && a.hip.y() > a.toe.y())) continue;
    const LegPoints b = pose_leg(body, out.swing, Vec2::Zero());
    out.swing_clearance_m = std::min({b.knee.y(), b.ankle.y(), b.toe.y()}) - a.toe.y();
    return out;
  }
  return std::nullopt;
}

}  // namespace strider::builder
