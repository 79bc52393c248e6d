#include "common/builder/cone_inertia.hpp"

#include <cmath>
#include <numbers>

namespace strider::builder {
namespace {

// Solid of revolution with radius varying linearly from r0 (z = 0) to r1
// (z = h), density rho: mass, first and second moments along the axis and the
// disc term, all exact polynomial integrals. Transverse inertia about the
// centre of mass = sum of disc terms (r^2/4 dm) + second moment - m zc^2.
struct Moments {
  double m = 0, m1 = 0, m2 = 0, disc = 0;
};

Moments linear_piece(double r0, double r1, double z0, double h, double rho) {
  const double pi = std::numbers::pi;
  const double d = r1 - r0;
  // integral over t in [0,1] of (r0 + d t)^2 t^n dt
  const double i0 = r0 * r0 + r0 * d + d * d / 3.0;
  const double i1 = r0 * r0 / 2.0 + 2.0 * r0 * d / 3.0 + d * d / 4.0;
  const double i2 = r0 * r0 / 3.0 + r0 * d / 2.0 + d * d / 5.0;
  // integral of (r0 + d t)^4 dt over [0,1]
  const double q = r0 * r0 * r0 * r0 + 2.0 * r0 * r0 * r0 * d + 2.0 * r0 * r0 * d * d +
                   r0 * d * d * d + d * d * d * d / 5.0;
  Moments out;
  out.m = rho * pi * h * i0;
  const double local1 = rho * pi * h * h * i1;          // about z0
  const double local2 = rho * pi * h * h * h * i2;      // about z0
  out.m1 = local1 + z0 * out.m;
  out.m2 = local2 + 2.0 * z0 * local1 + z0 * z0 * out.m;
  out.disc = rho * pi * h * q / 4.0;
  return out;
}

double inertia_about_com(const Moments& a, const Moments& b) {
  const double m = a.m + b.m;
  const double zc = (a.m1 + b.m1) / m;
  return a.disc + b.disc + a.m2 + b.m2 - m * zc * zc;
}

}  // namespace

std::optional<Frustum> limb_frustum(double mass_kg, double length_m, double com_fraction,
                                    double density_kg_m3) {
  if (!(com_fraction >= 0.25 && com_fraction <= 0.75)) return std::nullopt;
  // f = centre of mass from the larger end / length; k = small/large radius.
  // f(k) = (1 + 2k + 3k^2) / (4 (1 + k + k^2)) -> (3-4f)k^2 + (2-4f)k + (1-4f) = 0.
  const bool large_proximal = com_fraction <= 0.5;
  const double f = large_proximal ? com_fraction : 1.0 - com_fraction;
  const double a = 3.0 - 4.0 * f, b = 2.0 - 4.0 * f, c = 1.0 - 4.0 * f;
  const double k = (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
  const double volume = mass_kg / density_kg_m3;
  const double large = std::sqrt(3.0 * volume / (std::numbers::pi * length_m * (1.0 + k + k * k)));
  Frustum out;
  out.proximal_radius_m = large_proximal ? large : large * k;
  out.distal_radius_m = large_proximal ? large * k : large;
  const Moments piece =
      linear_piece(out.proximal_radius_m, out.distal_radius_m, 0.0, length_m, density_kg_m3);
  // Rescale to the exact mass (the shape fixes the distribution).
  const double scale = mass_kg / piece.m;
  out.inertia_kg_m2 = scale * inertia_about_com(piece, Moments{});
  return out;
}

std::optional<DoubleCone> trunk_double_cone(double mass_kg, double length_m, double com_fraction,
                                            double density_kg_m3) {
  if (!(com_fraction > 0.25 && com_fraction < 0.75)) return std::nullopt;
  // Same base radius, so masses are proportional to cone lengths a and b;
  // centre of mass from the rear = (2a + L) / 4  ->  a = 2c - L/2.
  const double c = com_fraction * length_m;
  DoubleCone out;
  out.rear_length_m = 2.0 * c - length_m / 2.0;
  const double volume = mass_kg / density_kg_m3;
  out.base_radius_m = std::sqrt(3.0 * volume / (std::numbers::pi * length_m));
  const double a = out.rear_length_m;
  const Moments rear = linear_piece(0.0, out.base_radius_m, 0.0, a, density_kg_m3);
  const Moments front = linear_piece(out.base_radius_m, 0.0, a, length_m - a, density_kg_m3);
  const double scale = mass_kg / (rear.m + front.m);
  out.inertia_kg_m2 = scale * inertia_about_com(rear, front);
  return out;
}

}  // namespace strider::builder
