// The start state of every committed model (issue 7): no joint of either leg
// starts under a passive torque (all activations 0) larger than its
// antagonist can hold at full activation, computed from the model's own
// muscles through the path and muscle-tendon code (tests/builder/joint_torque.hpp).
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/builder/species_input.hpp"
#include "common/model/model_loader.hpp"
#include "tests/builder/joint_torque.hpp"
#include "tests/builder/species_list.hpp"

namespace strider::builder {
namespace {

using testing::joint_muscles;
using testing::joint_torque_n_m;
using testing::kJoints;
using testing::kSpecies;
using testing::load_committed_model;
using testing::source_path;

TEST(StartTorque, NoJointStartsUnderMorePassiveTorqueThanItsAntagonistHolds) {
  std::printf("species        leg     joint  passive N m  antagonist N m  ratio\n");
  for (const char* name : kSpecies) {
    const CompiledModel m = load_committed_model(name);
    const auto input = load_species_file(source_path(std::string("models/species/") + name + ".xml"));
    ASSERT_TRUE(input.ok()) << to_string(input.errors());
    for (const Side side : {Side::kLeft, Side::kRight}) {
      const bool support = side == m.start.support_side;
      for (const char* joint : kJoints) {
        const auto [ext, flex] = joint_muscles(m, joint, side);
        const double passive = joint_torque_n_m(m, ext, 0) + joint_torque_n_m(m, flex, 0);
        // The antagonist of a passive torque is the muscle pulling the other way.
        const bool ext_opposes = joint_torque_n_m(m, ext, 1) * passive < 0;
        const Muscle& antagonist = ext_opposes ? ext : flex;
        const double active = std::abs(joint_torque_n_m(m, antagonist, 1) - joint_torque_n_m(m, antagonist, 0));
        std::printf("%-14s %-7s %-6s %11.1f %15.1f %6.3f\n", name, support ? "support" : "swing", joint,
                    std::abs(passive), active, std::abs(passive) / active);
        EXPECT_LE(std::abs(passive), active) << name << (support ? " support " : " swing ") << joint;
        // The swing-pose rule itself (docs/species-format.md "Swing pose"),
        // which takes the moment arm as constant: within 5% of the fraction.
        const double fraction = support ? 0 : input->value("swing_passive_torque_fraction");
        EXPECT_NEAR(std::abs(passive) / active, fraction, 0.05 * fraction + 1e-9)
            << name << (support ? " support " : " swing ") << joint;
      }
    }
  }
}

}  // namespace
}  // namespace strider::builder
