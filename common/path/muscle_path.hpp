#pragma once
// Muscle paths in the sagittal plane: a straight line, or a one-sided wrap
// over a cylinder (tangent-arc-tangent) as in docs/physics.md section 3 with
// the out-of-plane offset zero. Pure geometry, no ODE. Points are world
// coordinates (m). Both functions are cheap enough to call for every muscle
// every step: no allocation, at most three square roots and one atan2.
#include <Eigen/Core>

namespace strider::path {

using Vec2 = Eigen::Vector2d;

enum class PathStatus {
  kStraight,   // straight line origin -> insertion
  kWrapped,    // tangent - arc - tangent over the cylinder
  kInvalid,    // origin or insertion inside the cylinder: apply no force
};

struct PathGeometry {
  PathStatus status = PathStatus::kStraight;
  // Path length (m). 0 when kInvalid: the caller keeps its previous length
  // (docs/physics.md section 3: L is left unchanged, so dL/dt = 0).
  double length_m = 0;
  // Unit directions of the tension: the force on the origin body is
  // T * origin_dir at the origin point, on the insertion body
  // T * insertion_dir at the insertion point, and on the cylinder's body
  // T * cylinder_dir at the cylinder centre (zero unless wrapped). The
  // three sum to zero. All zero when kInvalid or when a straight path has
  // zero length (origin == insertion).
  Vec2 origin_dir = Vec2::Zero();
  Vec2 insertion_dir = Vec2::Zero();
  Vec2 cylinder_dir = Vec2::Zero();
  // Tangent points (wrapped only) for drawing.
  Vec2 tangent_origin = Vec2::Zero();
  Vec2 tangent_insertion = Vec2::Zero();
  // Arc angle (rad) in [0, pi] swept on the cylinder from tangent_origin to
  // tangent_insertion in the wrap direction (wrapped only; else 0).
  double wrap_angle_rad = 0;
};

PathGeometry straight(const Vec2& origin, const Vec2& insertion);

// direction = +1: path runs counter-clockwise about +z; -1: clockwise.
// When the counter-clockwise (or clockwise) route would need more than half a
// turn, the path is straight (a one-sided wrap); likewise when the arc would be
// shorter than 1e-10 rad. If the origin or the insertion is inside or on the
// cylinder the status is kInvalid.
// Preconditions: radius_m > 0; direction is +1 or -1 (any negative value is
// taken as -1, anything else as +1).
PathGeometry cylinder_wrap(const Vec2& origin, const Vec2& insertion, const Vec2& centre,
                           double radius_m, int direction);

}  // namespace strider::path
