#pragma once
// The compiled, immutable musculoskeletal model: what the XML loader produces
// and what the simulator and genome layout read. Plain data, no ODE.
//
// Frames and units (SI throughout):
// - World: x forward, y up, z out of the sagittal plane; rotation is about z,
//   counter-clockwise positive. The ground is the plane y = 0.
// - Segment frame: origin at the segment's proximal end, +x along the segment
//   towards its distal end, which is at (length_m, 0). For the trunk the
//   proximal end is the rear (tail) end and the distal end the front.
// - Joint angle = child segment angle - parent segment angle (rad).
#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/core/typed_index.hpp"

namespace strider {

using Vec2 = Eigen::Vector2d;

enum class Side { kNone, kLeft, kRight };
enum class SegmentRole { kTrunk, kThigh, kShank, kFoot };

// One value's provenance as the model file declares it (issue: a user must see
// which numbers are guesses).
struct ProvenanceItem {
  std::string what;    // e.g. "segment thigh_left mass_kg"
  std::string status;  // SOURCED, DERIVED or PLACEHOLDER
  std::string note;    // source or rule
};

struct Segment {
  std::string name;
  SegmentRole role = SegmentRole::kTrunk;
  Side side = Side::kNone;
  double mass_kg = 0;
  double inertia_kg_m2 = 0;  // about the centre of mass, pitch (z) axis
  double length_m = 0;
  Vec2 com_m = Vec2::Zero();  // centre of mass in the segment frame
  // Initial state, computed by the compiler from the start pose and Froude
  // rule (see docs/model-format.md): world centre of mass, angle, velocities.
  Vec2 initial_com_m = Vec2::Zero();
  double initial_angle_rad = 0;
  Vec2 initial_velocity_m_s = Vec2::Zero();
  double initial_angular_velocity_rad_s = 0;
};

struct Joint {
  std::string name;
  SegmentIndex parent;
  SegmentIndex child;  // the joint is at the child's proximal end (0, 0)
  Vec2 anchor_in_parent_m = Vec2::Zero();
  double lo_rad = 0;
  double hi_rad = 0;
  double initial_angle_rad = 0;
};

struct Attachment {
  SegmentIndex segment;
  Vec2 point_m = Vec2::Zero();  // in the segment frame
};

struct WrapCylinder {
  SegmentIndex segment;
  Vec2 centre_m = Vec2::Zero();  // in the segment frame
  double radius_m = 0;
  // +1: the path runs counter-clockwise about +z from origin to insertion;
  // -1: clockwise (the axis flipped). See docs/physics.md section 3.
  int direction = +1;
};

struct Muscle {
  std::string name;
  std::string group;  // e.g. "knee_extensor"; the mirror has the same group
  Side side = Side::kNone;
  Attachment origin;
  Attachment insertion;
  std::optional<WrapCylinder> wrap;
  double fmax_n = 0;            // isometric force F0 = PCSA x stress
  double fibre_length_m = 0;    // also the parallel element's slack length
  double tendon_length_m = 0;   // tendon slack length
  double vmax_fibre_lengths_per_s = 0;
  double serial_strain_at_fmax = 0;
  double parallel_strain_at_fmax = 0;
  double curvature_k = 0;       // Minetti-Alexander K
  bool activation_kinetics = false;
  MuscleIndex mirror;           // same group, other side
};

struct Contact {
  std::string name;
  SegmentIndex segment;
  Vec2 point_m = Vec2::Zero();  // in the segment frame
};

struct WorldSettings {
  double dt_s = 1e-4;
  double erp = 0.2;
  double cfm = 1e-10;
  double gravity_m_s2 = 9.81;  // acts along -y
  double time_limit_s = 3.0;
  double contact_stiffness_n_m = 1e5;
  double contact_damping_n_s_m = 1e3;
  double friction = 1.0;
};

// Fall bounds: crossing any ends the run as a fall.
struct FallBounds {
  double min_trunk_com_height_m = 0;
  double max_trunk_pitch_rad = 1.5;  // |trunk angle - initial trunk angle|
};

struct GenomeBounds {
  double cycle_time_min_s = 0.4;
  double cycle_time_max_s = 0.8;
  double activation_min = 0.0;
  double activation_max = 1.0;
};

struct StartConditions {
  double froude = 1.5;             // trunk speed v = sqrt(froude g h)
  Side support_side = Side::kLeft;  // the leg in stance at t = 0
  double trunk_angle_rad = 0;
};

// The method's bar for a run worth building on (docs/method.md "Good quality").
inline constexpr double kMethodGoodQualityDistanceM = 15.0;
inline constexpr double kMaxGoodQualityDistanceM = 1000.0;  // more is a unit slip

// How an evaluation's fitness is taken (element <evaluation>). Robustness:
// the genome is simulated once per combination of a start speed factor
// (every start velocity scaled by it) and a step factor (dt_s scaled by
// it), and the fitness is the worst of those distances, so a gait that only
// works from one exact start state, or only at one time step, is not
// rewarded.
struct EvaluationSettings {
  std::vector<double> start_speed_factors{1.0};  // 1..kMaxEvaluationFactors values in [0.5, 2]
  std::vector<double> step_factors{1.0};         // 1..kMaxEvaluationFactors values in (0, 1]
  // A run that falls (or diverges) scores its distance minus this fraction
  // of the distance a whole time limit at the start speed would cover: 0
  // (default) ends the run without a penalty; 1 makes a fall cost a whole
  // run, so fallen runs rank below nearly every run that stays up (the
  // method: "a run in which the animal falls over scores very badly").
  double fall_penalty_fraction = 0.0;  // [0, 10]
  // A run is good quality (worth building on) when it neither falls nor
  // diverges within the time limit and covers at least this distance: the
  // method's 15 m unless the model says otherwise (an explicit experiment,
  // e.g. the bar at another Froude number for a small animal).
  double good_quality_distance_m = kMethodGoodQualityDistanceM;  // (0, 1000]

  // The smallest step any of the runs uses (s): the search step.
  double finest_dt_s(double dt_s) const { return dt_s * *std::min_element(step_factors.begin(), step_factors.end()); }
};
inline constexpr std::size_t kMaxEvaluationFactors = 9;

// An explicit start state (element <start_state>), e.g. a gait's state at
// the end of a whole cycle (gait morphing). Without it the start-pose rules
// apply (docs/model-format.md "Starting conditions").
struct BodyStart {
  Vec2 com_m = Vec2::Zero();  // world centre of mass
  double angle_rad = 0;
  Vec2 velocity_m_s = Vec2::Zero();
  double angular_velocity_rad_s = 0;
};
struct MuscleStart {
  double ce_length_m = 0;          // contractile element length
  double path_velocity_m_s = 0;    // rate of change of the path length
  double activation = 0;           // used with activation_kinetics
};
struct StartState {
  double phase = 0;                  // fraction of a gait cycle done at t = 0, in [0, 1)
  std::vector<BodyStart> bodies;     // parallel to segments
  std::vector<MuscleStart> muscles;  // parallel to muscles, or empty: at rest at their start lengths
};

struct CompiledModel {
  std::string name;
  std::string source_file;
  std::string content_hash;  // SHA-256 of the file's bytes, hex
  std::string text;          // the model text, so a server can ship it
  WorldSettings world;
  FallBounds fall;
  GenomeBounds genome;
  StartConditions start;
  EvaluationSettings evaluation;
  std::optional<StartState> start_state;  // <start_state>; the segments' initial_* are copied from it
  std::vector<Segment> segments;
  std::vector<Joint> joints;
  std::vector<Muscle> muscles;   // genome order
  std::vector<Contact> contacts;
  std::vector<ProvenanceItem> provenance;
  std::string generated_by;      // how the file was made, if declared

  SegmentIndex trunk;
  double total_mass_kg = 0;
  double leg_length_m = 0;       // thigh + shank + foot of one leg (h)
  double trunk_speed_m_s = 0;    // initial, from the Froude rule

  const Segment& segment(SegmentIndex i) const { return segments[i.value]; }
  const Muscle& muscle(MuscleIndex i) const { return muscles[i.value]; }
};

}  // namespace strider
