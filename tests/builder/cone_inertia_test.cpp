// Checks the builder's shapes against textbook solid-cone formulas
// (I_com = 3/20 m r^2 + 3/80 m h^2, centre of mass h/4 from the base),
// composed independently of the builder's integrals.
#include "common/builder/cone_inertia.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "tests/builder/textbook_cones.hpp"

namespace strider::builder {
namespace {

using textbook::Body;
using textbook::combine;
using textbook::cone;
using textbook::frustum;

TEST(ConeInertia, LimbFrustumMatchesConeDifference) {
  for (const double c : {0.26, 0.4285, 0.4935, 0.5562, 0.7}) {
    const auto f = limb_frustum(12.5, 0.45, c, 1000);
    ASSERT_TRUE(f.has_value());
    const Body b = frustum(1000, f->proximal_radius_m, f->distal_radius_m, 0.45);
    EXPECT_NEAR(b.m, 12.5, 1e-9 * 12.5) << c;
    EXPECT_NEAR(b.zc / 0.45, c, 1e-9) << c;
    EXPECT_NEAR(f->inertia_kg_m2, b.i, 1e-9 * b.i) << c;
  }
}

TEST(ConeInertia, CylinderAtHalfLength) {
  const auto f = limb_frustum(2.0, 0.3, 0.5, 1056);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->proximal_radius_m, f->distal_radius_m, 1e-12);
  const double r = f->proximal_radius_m;
  EXPECT_NEAR(f->inertia_kg_m2, 2.0 * (3 * r * r + 0.09) / 12.0, 1e-12);
}

TEST(ConeInertia, TrunkDoubleConeMatchesTwoCones) {
  for (const double c : {0.3, 0.5, 0.626}) {
    const double m = 48.1, len = 0.51, rho = 1000;
    const auto d = trunk_double_cone(m, len, c, rho);
    ASSERT_TRUE(d.has_value());
    const double a = d->rear_length_m;
    const Body rear = cone(rho, d->base_radius_m, a, 0.0, +1);
    const Body front = cone(rho, d->base_radius_m, len - a, len, -1);
    const Body both = combine(rear, front, +1);
    EXPECT_NEAR(both.m, m, 1e-9 * m);
    EXPECT_NEAR(both.zc / len, c, 1e-9);
    EXPECT_NEAR(d->inertia_kg_m2, both.i, 1e-9 * both.i);
  }
}

TEST(ConeInertia, RejectsImpossibleCentresOfMass) {
  EXPECT_FALSE(limb_frustum(1, 1, 0.2, 1000).has_value());
  EXPECT_FALSE(limb_frustum(1, 1, 0.8, 1000).has_value());
  EXPECT_FALSE(trunk_double_cone(1, 1, 0.25, 1000).has_value());
  EXPECT_FALSE(trunk_double_cone(1, 1, 0.75, 1000).has_value());
}

}  // namespace
}  // namespace strider::builder
