#include "common/model/joint_spin.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "common/model/model_loader.hpp"
#include "tests/model/model_test_util.hpp"

namespace strider {
namespace {

std::size_t index_of(const CompiledModel& m, const std::string& name) {
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    if (m.segments[i].name == name) return i;
  }
  ADD_FAILURE() << "no segment " << name;
  return 0;
}

JointIndex joint_of(const CompiledModel& m, const std::string& name) {
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    if (m.joints[i].name == name) return JointIndex{i};
  }
  ADD_FAILURE() << "no joint " << name;
  return JointIndex{0};
}

// A point's velocity on a segment: v_com + omega z x (p - com).
Vec2 point_velocity(const Segment& s, const Vec2& world_p) {
  const Vec2 r = world_p - s.initial_com_m;
  const double w = s.initial_angular_velocity_rad_s;
  return s.initial_velocity_m_s + Vec2(-w * r.y(), w * r.x());
}

TEST(JointSpin, TurnsTheDistalSegmentsRigidlyAboutTheJointOnly) {
  const CompiledModel before = load_model_text(test::valid_model(), "m.xml").value();
  CompiledModel after = before;
  const JointIndex knee = joint_of(after, "knee_left");
  const Vec2 knee_at = initial_joint_position_m(after, knee);
  const double omega = 7.5;
  add_joint_spin(after, knee, omega);
  for (std::size_t s = 0; s < after.segments.size(); ++s) {
    const Segment& a = after.segments[s];
    const Segment& b = before.segments[s];
    const bool distal = a.name == "shank_left" || a.name == "foot_left";
    EXPECT_NEAR(a.initial_angular_velocity_rad_s - b.initial_angular_velocity_rad_s, distal ? omega : 0, 1e-12)
        << a.name;
    if (!distal) {
      EXPECT_EQ(a.initial_velocity_m_s, b.initial_velocity_m_s) << a.name;
    }
  }
  // The ankle (a point of both shank and foot) moves as a point turning
  // about the knee, so the two segments stay joined.
  const JointIndex ankle = joint_of(after, "ankle_left");
  const Vec2 ankle_at = initial_joint_position_m(after, ankle);
  const Segment& shank = after.segments[index_of(after, "shank_left")];
  const Segment& foot = after.segments[index_of(after, "foot_left")];
  const Segment& shank0 = before.segments[index_of(before, "shank_left")];
  const Vec2 r = ankle_at - knee_at;
  const Vec2 expected = point_velocity(shank0, ankle_at) + Vec2(-omega * r.y(), omega * r.x());
  EXPECT_NEAR((point_velocity(shank, ankle_at) - expected).norm(), 0, 1e-12);
  EXPECT_NEAR((point_velocity(foot, ankle_at) - expected).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace strider
