#pragma once
// One ODE world built from a CompiledModel: the only type that touches ODE
// (through a private implementation, so this header does not include ODE).
// One SimWorld per thread at a time; each owns its ODE world, its own
// self-threaded step implementation and its contact joint group.
//
// Bodies sit at each segment's centre of mass with the model's mass; the
// pitch (z) inertia is the model's and the two other principal inertias are
// set equal to it so the 3-D tensor is valid. Each joint is a ball joint plus
// a one-axis angular motor carrying the limits: in the plane, a hinge about z
// with limits at 3 constraint rows instead of 5. Motion stays in z = 0
// exactly, without a plane constraint (see sim_world.cpp).
//
// Step order (timing convention): at time t_n the muscle paths are measured
// from the bodies' state at t_n (path velocity = backward difference with
// the path length at t_{n-1}), the muscles are solved for t_n, their forces
// applied, ground contacts created for points below y = 0 at t_n, and then
// dWorldStep advances to t_{n+1}. The path is thus updated before the muscle
// solve (no one-step lag; docs/physics.md section 5.1).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "common/model/model.hpp"

namespace strider::sim {

struct WorldOptions {
  double dt_s = 0;              // 0: the model's world.dt_s
  bool muscles_enabled = true;  // false: the bare chain (no muscle forces)
  bool hold_trunk = false;      // true: the trunk is fixed to the world (model checks)
  // Every start velocity (linear and angular) scaled by this factor: the
  // same pose entered a little faster or slower (robust fitness).
  double start_speed_factor = 1.0;
};

// What one step produced (energies are this step's increments).
struct StepReport {
  bool solver_trouble = false;
  std::string solver_message;  // set only when solver_trouble
  double metabolic_energy_j = 0;
  double mechanical_energy_j = 0;
};

class SimWorld {
 public:
  SimWorld(const CompiledModel& model, const WorldOptions& options);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  // Advances one time step with the given excitation per muscle (model
  // order, in [0, 1]); ignored when muscles are disabled.
  // Precondition: excitations.size() == model.muscles.size().
  StepReport step(const std::vector<double>& excitations);

  double dt_s() const;
  double time_s() const;
  std::size_t steps() const;

  Vec2 com_m(SegmentIndex s) const;          // world centre of mass
  double angle_rad(SegmentIndex s) const;    // segment angle about z
  Vec2 velocity_m_s(SegmentIndex s) const;
  // World position of a point given in the segment's frame.
  Vec2 point_m(SegmentIndex s, const Vec2& in_segment_m) const;
  // Whether contact c was below the ground at the start of the last step.
  bool contact_active(ContactIndex c) const;
  // Tension of muscle m in the last step (N) and its path length (m).
  double tension_n(MuscleIndex m) const;
  double path_length_m(MuscleIndex m) const;
  // Contractile element (fibre) length of muscle m now (m). The muscle model
  // has no force-length limit, so a path far shorter than the tendon can
  // drive it to zero or below: a state no body can be in.
  double ce_length_m(MuscleIndex m) const;
  // Largest |z| of any body centre and largest tilt of any body's z axis
  // away from world z, now (m, rad).
  double out_of_plane_m() const;
  double tilt_rad() const;
  // Kinetic plus gravitational potential energy of all bodies (J), the
  // ground y = 0 as the zero of potential energy.
  double body_energy_j() const;
  // False if any body position or velocity is NaN or infinite.
  bool state_finite() const;
  // The whole state now, as a model's <start_state> holds it (phase 0: the
  // controller's phase is the caller's): every body, and every muscle's
  // contractile length, path velocity and activation. A world built from a
  // model with this state continues the motion.
  StartState capture_state();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace strider::sim
