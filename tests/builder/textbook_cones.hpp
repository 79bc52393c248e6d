#pragma once
// Textbook solid-cone formulas (I_com = 3/20 m r^2 + 3/80 m h^2, centre of
// mass 3/4 of the height from the apex), composed by parallel axes. Used to
// check the builder's inertias independently of its own integrals.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace strider::builder::textbook {

struct Body {
  double m, zc, i;  // mass, centre of mass on the axis, inertia about the centre of mass
};

inline Body cone(double rho, double r, double h, double z_apex, int s) {
  const double m = rho * std::numbers::pi * r * r * h / 3.0;
  return {m, z_apex + s * 0.75 * h, 3.0 / 20.0 * m * r * r + 3.0 / 80.0 * m * h * h};
}

inline Body combine(const Body& a, const Body& b, double sign_b) {
  const double m = a.m + sign_b * b.m;
  const double zc = (a.m * a.zc + sign_b * b.m * b.zc) / m;
  const double i = a.i + a.m * (a.zc - zc) * (a.zc - zc) + sign_b * (b.i + b.m * (b.zc - zc) * (b.zc - zc));
  return {m, zc, i};
}

// Frustum from z = 0 (radius r0) to z = h (radius r1), r0 != r1: the big
// cone minus its tip.
inline Body frustum(double rho, double r0, double r1, double h) {
  const double big = std::max(r0, r1), small = std::min(r0, r1);
  const double H = h * big / (big - small);
  if (r0 >= r1) return combine(cone(rho, big, H, H, -1), cone(rho, small, H - h, H, -1), -1);
  return combine(cone(rho, big, H, h - H, +1), cone(rho, small, H - h, h - H, +1), -1);
}

// The frustum of mass m, length h, density rho whose centre of mass is at
// c h from z = 0 (0.25 < c < 0.75; 0.5 is a cylinder): radius ratio found by bisection.
inline Body frustum_for(double m, double h, double c, double rho) {
  if (c == 0.5) {  // a cylinder: I = m (3 r^2 + h^2) / 12
    const double r2 = m / rho / (std::numbers::pi * h);
    return {m, h / 2, m * (3 * r2 + h * h) / 12};
  }
  const bool large_first = c < 0.5;
  const double f = large_first ? c : 1 - c;
  double lo = 0, hi = 1;
  for (int it = 0; it < 200; ++it) {
    const double k = 0.5 * (lo + hi);
    const double fk = (1 + 2 * k + 3 * k * k) / (4 * (1 + k + k * k));
    (fk < f ? lo : hi) = k;
  }
  const double k = 0.5 * (lo + hi);
  const double big = std::sqrt(3 * m / rho / (std::numbers::pi * h * (1 + k + k * k)));
  return large_first ? frustum(rho, big, big * k, h) : frustum(rho, big * k, big, h);
}

// Two cones sharing a base, total length len, centre of mass at c len from
// the rear apex; the split follows from the centre of mass by bisection.
inline Body double_cone_for(double m, double len, double c, double rho) {
  const double r = std::sqrt(3 * m / rho / (std::numbers::pi * len));
  double lo = 0, hi = len;
  for (int it = 0; it < 200; ++it) {
    const double a = 0.5 * (lo + hi);
    const Body b = combine(cone(rho, r, a, 0, +1), cone(rho, r, len - a, len, -1), +1);
    (b.zc < c * len ? lo : hi) = a;
  }
  const double a = 0.5 * (lo + hi);
  return combine(cone(rho, r, a, 0, +1), cone(rho, r, len - a, len, -1), +1);
}

}  // namespace strider::builder::textbook
