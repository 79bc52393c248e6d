#include "common/model/joint_spin.hpp"

#include <vector>

#include <Eigen/Geometry>

namespace strider {

Vec2 initial_joint_position_m(const CompiledModel& m, JointIndex j) {
  const Segment& child = m.segment(m.joints[j.value].child);
  return child.initial_com_m - Eigen::Rotation2Dd(child.initial_angle_rad) * child.com_m;
}

void add_joint_spin(CompiledModel& m, JointIndex j, double omega_rad_s) {
  const Vec2 pivot = initial_joint_position_m(m, j);
  // The subtree below the joint: the child, then every segment whose parent
  // is already in it (joints form a tree, so n passes suffice).
  std::vector<bool> moving(m.segments.size(), false);
  moving[m.joints[j.value].child.value] = true;
  for (std::size_t pass = 0; pass < m.segments.size(); ++pass) {
    for (const Joint& jt : m.joints) {
      if (moving[jt.parent.value]) moving[jt.child.value] = true;
    }
  }
  for (std::size_t s = 0; s < m.segments.size(); ++s) {
    if (!moving[s]) continue;
    Segment& seg = m.segments[s];
    const Vec2 r = seg.initial_com_m - pivot;
    seg.initial_angular_velocity_rad_s += omega_rad_s;
    seg.initial_velocity_m_s += Vec2(-omega_rad_s * r.y(), omega_rad_s * r.x());  // omega z x r
  }
}

}  // namespace strider
