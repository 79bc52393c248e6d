#pragma once
// Planar kinematics of one leg and the mid-stance pose rule
// (docs/species-format.md "Pose"): the support leg's knee and ankle angles
// come from the input; its hip angle is chosen so that the contact point lies
// vertically below the whole body's centre of mass (the definition of mid
// stance); the swing leg takes the support leg's angles with extra flexion
// at each joint (the builder's swing-pose rule chooses how much). World
// frame: x forward, y up; angles counter-clockwise.
#include <array>
#include <optional>

#include <Eigen/Core>

namespace strider::builder {

using Vec2 = Eigen::Vector2d;

// Joint angles (child angle - parent angle), rad.
struct LegAngles {
  double hip_rad = 0;
  double knee_rad = 0;
  double ankle_rad = 0;
};

// What posing needs to know of the body. Index 0 thigh, 1 shank, 2 foot.
struct PoseBody {
  double trunk_angle_rad = 0;
  double trunk_mass_kg = 0;
  Vec2 trunk_com_from_hip_m = Vec2::Zero();  // world offset at trunk_angle_rad
  std::array<double, 3> length_m{};
  std::array<double, 3> com_fraction{};
  std::array<double, 3> mass_kg{};
};

struct LegPoints {
  Vec2 hip = Vec2::Zero(), knee = Vec2::Zero(), ankle = Vec2::Zero(), toe = Vec2::Zero();
  std::array<double, 3> segment_angle_rad{};  // world angles of thigh, shank, foot
  Vec2 mass_moment_kg_m = Vec2::Zero();       // sum of m * com (world)
};

// Forward kinematics with the hip at `hip`.
LegPoints pose_leg(const PoseBody& body, const LegAngles& angles, const Vec2& hip);

struct MidStance {
  LegAngles support;
  LegAngles swing;
  double swing_clearance_m = 0;  // lowest swing-leg joint or toe above the support toe
};

// Flexion of the swing leg's joints beyond the support angles, rad (each >= 0):
// the hip and ankle angles rise, the knee angle falls.
struct SwingFlexion {
  double hip_rad = 0;
  double knee_rad = 0;
  double ankle_rad = 0;
};

// knee_rad < 0 (flexed). Returns nothing if no hip angle puts the toe below
// the centre of mass with the toe the lowest point of the support leg.
std::optional<MidStance> solve_mid_stance(const PoseBody& body, double knee_rad, double ankle_rad,
                                          const SwingFlexion& swing_flexion);

}  // namespace strider::builder
