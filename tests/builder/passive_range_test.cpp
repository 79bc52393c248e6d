// Joint excursion is limited by the muscles (docs/method.md: joint limits are set
// to extreme values; muscle and tendon lengths limit the range). Every
// committed model, trunk held, all activations 0, is swung hard at one joint
// of both legs at a time, each way, and must stay clear of the wide limit
// stops; the knee may not hyperextend more than kMaxKneeHyperextensionDeg.
// A knee with an anatomical extension stop (knee_hyperextension_limit_deg,
// Homo: the ligaments lock a human knee) may reach that stop, but no further.
//
// "Hard": the joint starts turning at omega = 2 v / d, v = sqrt(froude g h)
// the start trunk speed and d the distance from the joint to that leg's
// contact point (toe), so the toe starts moving at twice the start trunk
// speed relative to the joint, the speed the method gives the swing foot.
// The legs start in their start poses (support and swing). Prints the
// passive range (min/max joint angle reached over all runs, both legs) of
// every joint, the table in models/README.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "common/model/joint_spin.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/sim_world.hpp"
#include "tests/builder/committed_model.hpp"
#include "tests/builder/held_model.hpp"

namespace strider::builder {
namespace {

using namespace testing;  // strider::builder::testing

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMaxKneeHyperextensionDeg = 5.0;  // knee angle 0 = straight, > 0 hyperextended
constexpr double kStopMarginDeg = 5.0;             // closest allowed approach to a limit stop
// ODE enforces a stop softly (the world's ERP): a joint swung hard into it
// passes it by a fraction of a degree for a few steps.
constexpr double kStopOvershootDeg = 0.5;
constexpr double kSwingTimeS = 1.0;

Vec2 toe_position_m(const CompiledModel& m, Side side) {
  for (const Contact& c : m.contacts) {
    const Segment& foot = m.segment(c.segment);
    if (foot.side != side) continue;
    return foot.initial_com_m + Eigen::Rotation2Dd(foot.initial_angle_rad) * (c.point_m - foot.com_m);
  }
  throw std::runtime_error(m.name + ": no contact on a leg");
}

struct Range {
  double lo_rad = 1e9, hi_rad = -1e9;
};

// One run: joints named `joint` (hip/knee/ankle) of both legs spun `sign`
// (+1 increasing joint angle). Widens `range` (per model joint).
void swing(const CompiledModel& base, const std::string& joint, int sign, std::vector<Range>& range) {
  CompiledModel m = base;
  lift_clear_at_rest(m);
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    if (m.joints[j].name.rfind(joint + "_", 0) != 0) continue;
    const Side side = m.segment(m.joints[j].child).side;
    const double d = (toe_position_m(m, side) - initial_joint_position_m(m, JointIndex{j})).norm();
    add_joint_spin(m, JointIndex{j}, sign * 2.0 * m.trunk_speed_m_s / d);
  }
  sim::SimWorld world(m, trunk_held());
  const std::vector<double> off(m.muscles.size(), 0.0);
  std::vector<double> q = start_angles(m);
  const auto steps = static_cast<std::size_t>(std::llround(kSwingTimeS / world.dt_s()));
  for (std::size_t i = 0; i < steps; ++i) {
    const sim::StepReport r = world.step(off);
    ASSERT_FALSE(r.solver_trouble) << m.name << " " << r.solver_message;
    ASSERT_TRUE(world.state_finite()) << m.name << " at step " << i;
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      const Joint& jt = m.joints[j];
      q[j] = followed_angle(world, jt, q[j]);
      range[j].lo_rad = std::min(range[j].lo_rad, q[j]);
      range[j].hi_rad = std::max(range[j].hi_rad, q[j]);
    }
  }
}

// One test per species, so a failure names it; each prints its row of the
// models/README.md table.
class PassiveRange : public ::testing::TestWithParam<const char*> {};

// Swings every joint of `name` both ways, checks the stops and prints the
// README row; returns the largest knee angle reached (rad).
double swing_all_and_check_stops(const char* name) {
  const CompiledModel m = load_committed_model(name);
  std::vector<Range> range(m.joints.size());
  for (const char* joint : {"hip", "knee", "ankle"}) {
    for (const int sign : {+1, -1}) swing(m, joint, sign, range);
  }
  std::string row = std::string("| ") + name;
  double knee_max = -1e9;
  for (const char* joint : {"hip", "knee", "ankle"}) {
    Range all;
    double lo = 0, hi = 0;
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      const Joint& jt = m.joints[j];
      if (jt.name.rfind(std::string(joint) + "_", 0) != 0) continue;
      all.lo_rad = std::min(all.lo_rad, range[j].lo_rad);
      all.hi_rad = std::max(all.hi_rad, range[j].hi_rad);
      lo = jt.lo_rad;
      hi = jt.hi_rad;
      EXPECT_GT(range[j].lo_rad, jt.lo_rad + kStopMarginDeg * kDeg) << name << " " << jt.name << " near its low stop";
      const bool anatomical_stop = std::string(joint) == "knee" && jt.hi_rad <= kMaxKneeHyperextensionDeg * kDeg;
      if (anatomical_stop) {
        EXPECT_LT(range[j].hi_rad, jt.hi_rad + kStopOvershootDeg * kDeg) << name << " " << jt.name << " past its stop";
      } else {
        EXPECT_LT(range[j].hi_rad, jt.hi_rad - kStopMarginDeg * kDeg) << name << " " << jt.name << " near its high stop";
      }
    }
    if (std::string(joint) == "knee") knee_max = all.hi_rad;
    char cell[96];
    std::snprintf(cell, sizeof cell, " | %.0f / %.0f (%.0f / %.0f)", all.lo_rad / kDeg, all.hi_rad / kDeg, lo / kDeg,
                  hi / kDeg);
    row += cell;
  }
  char cell[48];
  std::snprintf(cell, sizeof cell, " | %.1f |", std::max(0.0, knee_max / kDeg));
  std::printf("passive range, deg: | species | hip | knee | ankle (min / max reached, both legs; limit stops lo / hi) "
              "| knee hyperextension |\n%s%s\n",
              row.c_str(), cell);
  return knee_max;
}

TEST_P(PassiveRange, HardSwingsWithMusclesOffStayClearOfTheStopsAndTheKneeBarelyHyperextends) {
  const char* name = GetParam();
  const double knee_max = swing_all_and_check_stops(name);
  const CompiledModel m = load_committed_model(name);
  bool anatomical_stop = false;
  for (const Joint& j : m.joints)
    if (j.name.rfind("knee_", 0) == 0 && j.hi_rad <= kMaxKneeHyperextensionDeg * kDeg) anatomical_stop = true;
  EXPECT_LE(knee_max / kDeg, kMaxKneeHyperextensionDeg + (anatomical_stop ? kStopOvershootDeg : 0.0))
      << name << ": knee hyperextends";
}

INSTANTIATE_TEST_SUITE_P(EverySpecies, PassiveRange, ::testing::ValuesIn(kSpecies),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });

}  // namespace
}  // namespace strider::builder
