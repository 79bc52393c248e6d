#pragma once
// Test and probe hook: give a model's initial state an extra angular velocity
// at one joint. The joint's child and every segment distal to it turn
// rigidly about the joint at omega_rad_s (added to what they had), so the
// joint angle starts changing at omega_rad_s and no other joint's does.
// Used by the passive-range checks (tests/builder/passive_range_test.cpp):
// a leg swung hard with all muscles off.
#include "common/core/typed_index.hpp"
#include "common/model/model.hpp"

namespace strider {

// Precondition: j < m.joints.size(). The initial state must be consistent
// (as the loader makes it): joint positions come from the child's initial
// centre of mass and angle.
void add_joint_spin(CompiledModel& m, JointIndex j, double omega_rad_s);

// World position of a joint in the model's initial state (the child's
// proximal end).
Vec2 initial_joint_position_m(const CompiledModel& m, JointIndex j);

}  // namespace strider
