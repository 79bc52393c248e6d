// Checks every committed model, loaded with the model loader, against its
// species input: masses, lengths, inertia from the cone formulas, and the
// support leg's muscles at rest length with their target moment arms in the
// mid-stance pose (paths from strider::path).
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/builder/species_input.hpp"
#include "common/model/model_loader.hpp"
#include "common/path/muscle_path.hpp"
#include "tests/builder/joint_torque.hpp"
#include "tests/builder/species_list.hpp"
#include "tests/builder/textbook_cones.hpp"

namespace strider::builder {
namespace {

using testing::kSpecies;
using testing::moment_arm_m;
using testing::path_length;
using testing::world_point;
using testing::source_path;

struct Loaded {
  SpeciesInput input;
  CompiledModel model;
};

Loaded load(const std::string& name) {
  auto in = load_species_file(source_path("models/species/" + name + ".xml"));
  auto m = load_model_file(source_path("models/" + name + ".xml"));
  // gtest reports an exception as a failure of the test that threw it.
  if (!in.ok()) throw std::runtime_error(to_string(in.errors()));
  if (!m.ok()) throw std::runtime_error(name + "\n" + to_string(m.errors()));
  return {in.value(), m.value()};
}

TEST(ModelChecks, EveryModelLoadsWithoutDiagnostics) {
  for (const char* name : kSpecies) {
    const auto m = load_model_file(source_path(std::string("models/") + name + ".xml"));
    EXPECT_TRUE(m.ok()) << name << "\n" << to_string(m.errors());
  }
}

TEST(ModelChecks, MassesAndLengthsEqualTheInputs) {
  for (const char* name : kSpecies) {
    const Loaded l = load(name);
    const double mass = l.input.value("body_mass_kg");
    EXPECT_NEAR(l.model.total_mass_kg, mass, 1e-9) << name;
    EXPECT_NEAR(l.model.leg_length_m, l.input.value("leg_length_m"), 1e-9) << name;
    for (const Segment& s : l.model.segments) {
      if (s.role == SegmentRole::kTrunk) continue;
      const char* seg = s.role == SegmentRole::kThigh ? "thigh" : s.role == SegmentRole::kShank ? "shank" : "foot";
      EXPECT_NEAR(s.mass_kg, mass * l.input.value(std::string(seg) + "_mass_fraction"), 1e-9) << name << " " << s.name;
      EXPECT_NEAR(s.com_m.x() / s.length_m, l.input.value(std::string(seg) + "_com_fraction"), 1e-12) << s.name;
    }
  }
}

TEST(ModelChecks, InertiaIsTheConeFormula) {
  for (const char* name : kSpecies) {
    const Loaded l = load(name);
    const double rho = l.input.value("segment_density_kg_m3");
    for (const Segment& s : l.model.segments) {
      const double c = s.com_m.x() / s.length_m;
      const textbook::Body b = s.role == SegmentRole::kTrunk ? textbook::double_cone_for(s.mass_kg, s.length_m, c, rho)
                                                             : textbook::frustum_for(s.mass_kg, s.length_m, c, rho);
      EXPECT_NEAR(b.m, s.mass_kg, 1e-9 * s.mass_kg) << name << " " << s.name;
      EXPECT_NEAR(s.inertia_kg_m2, b.i, 1e-8 * b.i) << name << " " << s.name;
    }
  }
}

TEST(ModelChecks, SupportLegMusclesAtRestLengthWithTargetMomentArms) {
  for (const char* name : kSpecies) {
    const Loaded l = load(name);
    const double h = l.input.value("leg_length_m");
    ASSERT_EQ(l.model.muscles.size(), 12u) << name;
    for (const Muscle& mu : l.model.muscles) {
      if (mu.side != l.model.start.support_side) continue;
      path::PathStatus status{};
      const double rest = mu.fibre_length_m + mu.tendon_length_m;
      EXPECT_NEAR(path_length(l.model, mu, 0, &status), rest, 1e-9 * rest) << name << " " << mu.name;
      // Knee and ankle muscles wrap (the flexor is the extensor's copy).
      const bool wrapped_expected = mu.group.rfind("hip", 0) != 0;
      EXPECT_EQ(status, wrapped_expected ? path::PathStatus::kWrapped : path::PathStatus::kStraight)
          << name << " " << mu.name;
      const double dl_dq = moment_arm_m(l.model, mu);
      const std::string joint = mu.group.substr(0, mu.group.find('_'));
      const double target = l.input.value(joint + "_extensor_moment_arm_per_leg_length") * h;
      EXPECT_NEAR(std::abs(dl_dq), target, 0.02 * target) << name << " " << mu.name;
      // Extension lowers the hip and ankle angles and raises the knee's: an
      // extensor lengthens when its joint flexes.
      const bool extensor = mu.group.find("extensor") != std::string::npos;
      const int flex_sign = mu.group.rfind("knee", 0) == 0 ? -1 : +1;
      EXPECT_GT((extensor ? 1 : -1) * flex_sign * dl_dq, 0) << name << " " << mu.name;
    }
  }
}

TEST(ModelChecks, MirrorMusclesShareTheirGeometry) {
  const Loaded l = load("allosaurus");
  for (const Muscle& mu : l.model.muscles) {
    const Muscle& other = l.model.muscle(mu.mirror);
    EXPECT_EQ(other.group, mu.group);
    EXPECT_NE(other.side, mu.side);
    EXPECT_EQ(other.origin.point_m, mu.origin.point_m);
    EXPECT_EQ(other.insertion.point_m, mu.insertion.point_m);
    EXPECT_EQ(other.fmax_n, mu.fmax_n);
  }
}

TEST(ModelChecks, StartPoseHasTheSwingFootClearAndTheContactUnderTheCentreOfMass) {
  for (const char* name : kSpecies) {
    const Loaded l = load(name);
    const CompiledModel& m = l.model;
    Vec2 com = Vec2::Zero();
    for (const Segment& s : m.segments) com += s.mass_kg * s.initial_com_m;
    com /= m.total_mass_kg;
    for (const Contact& c : m.contacts) {
      const Segment& foot = m.segment(c.segment);
      const Vec2 p = world_point(foot, c.point_m);
      if (foot.side == m.start.support_side) {
        EXPECT_NEAR(p.y(), 0, 1e-9) << name;
        EXPECT_NEAR(p.x(), com.x(), 1e-6 * m.leg_length_m) << name;
      } else {
        EXPECT_GT(p.y(), 0.05 * m.leg_length_m) << name;
      }
    }
  }
}

}  // namespace
}  // namespace strider::builder
