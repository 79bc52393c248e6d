#pragma once
// Segment shapes for moments of inertia (docs/method.md "Model"): a limb segment
// is a truncated cone (frustum) whose centre of mass matches the input; the
// trunk is two circular cones base to base, the split point set by the
// centre of mass. Uniform density; the radius follows from mass, length and
// density. Inertia is about the centre of mass, transverse (pitch) axis.
#include <optional>

namespace strider::builder {

struct Frustum {
  double proximal_radius_m = 0;
  double distal_radius_m = 0;
  double inertia_kg_m2 = 0;
};

// Precondition: mass_kg, length_m, density_kg_m3 > 0. Returns nothing if
// com_fraction (centre of mass from the proximal end / length) is outside
// [0.25, 0.75], the range a frustum can have.
std::optional<Frustum> limb_frustum(double mass_kg, double length_m, double com_fraction,
                                    double density_kg_m3);

struct DoubleCone {
  double rear_length_m = 0;  // apex at the rear (proximal) end to the shared base
  double base_radius_m = 0;
  double inertia_kg_m2 = 0;
};

// Returns nothing if com_fraction is outside (0.25, 0.75), the range two cones
// sharing a base can have.
std::optional<DoubleCone> trunk_double_cone(double mass_kg, double length_m, double com_fraction,
                                            double density_kg_m3);

}  // namespace strider::builder
