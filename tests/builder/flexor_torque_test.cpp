// Flexor against extensor in every committed model (issue 7): isometric
// torque at full activation in the mid-stance pose, computed from the model's
// own muscles through the path and muscle-tendon code
// (tests/builder/joint_torque.hpp).
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/model/model_loader.hpp"
#include "tests/builder/joint_torque.hpp"
#include "tests/builder/species_list.hpp"

namespace strider::builder {
namespace {

using namespace testing;  // strider::builder::testing

// Isometric torque at full activation in the support leg's mid-stance pose:
// the figures of issue 7's flexor table (printed, and the method's rule
// checked: the flexor is the extensor's copy with flexor_share of its mass).
TEST(FlexorTorque, FlexorIsometricTorqueIsTheFlexorShareOfTheExtensors) {
  std::printf("species        joint  extensor N m  flexor N m  ratio\n");
  for (const char* name : kSpecies) {
    const CompiledModel m = load_committed_model(name);
    for (const char* joint : kJoints) {
      const auto [ext, flex] = joint_muscles(m, joint, m.start.support_side);
      const double te = tension_n(m, ext, 1) * std::abs(moment_arm_m(m, ext));
      const double tf = tension_n(m, flex, 1) * std::abs(moment_arm_m(m, flex));
      std::printf("%-14s %-6s %12.1f %11.1f %6.3f\n", name, joint, te, tf, tf / te);
      // Every species' flexor_share is 0.59 (docs/method.md's human proportion).
      EXPECT_NEAR(tf / te, 0.59, 0.59 * 0.02) << name << " " << joint;
    }
  }
}

}  // namespace
}  // namespace strider::builder
