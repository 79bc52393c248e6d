#include "common/sim/sim_world.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>

#include "common/muscle/muscle_tendon.hpp"
#include "common/path/muscle_path.hpp"
#include "common/sim/ode_runtime.hpp"

namespace strider::sim {
namespace {

// 2-D pose of a body, read once per step.
struct Pose {
  double x = 0, y = 0, c = 1, s = 0;  // centre of mass and cos/sin of the angle
};

struct MuscleRuntime {
  muscle::MuscleParams params;
  std::size_t origin_body = 0, insertion_body = 0, wrap_body = 0;
  Vec2 origin_local = Vec2::Zero();     // relative to the body's centre of mass
  Vec2 insertion_local = Vec2::Zero();
  Vec2 wrap_local = Vec2::Zero();
  bool wrapped = false;
  double radius_m = 0;
  int direction = 1;
  bool kinetics = false;
  double length_m = 0;   // path length at the previous step
  double ce_length_m = 0;
  double active = 0;
  double tension_n = 0;
};

struct ContactRuntime {
  std::size_t body = 0;
  Vec2 local = Vec2::Zero();  // relative to the body's centre of mass
  bool active = false;
};

}  // namespace

struct SimWorld::Impl {
  dWorldID world = nullptr;
  dJointGroupID contacts = nullptr;
  dThreadingImplementationID threading = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<Vec2> com_local;  // centre of mass in each segment frame
  std::vector<Pose> poses;
  std::vector<MuscleRuntime> muscles;
  std::vector<ContactRuntime> contact_points;
  bool muscles_enabled = true;
  double dt = 1e-4;
  double gravity_m_s2 = 9.81;
  std::size_t steps = 0;
  dSurfaceParameters surface{};
  struct Limit {
    dJointID motor;
    std::size_t parent, child;
    double mid_rad;  // centre of the joint's range
    double cos_mid, sin_mid;
    double cos_half;  // cos of half the range: inside <=> cos(angle - mid) > cos_half
  };
  std::vector<Limit> limits;

  // A user-mode angular motor is told its angle each step: child - parent,
  // unwrapped to within half a turn of the range's centre, so the angle is
  // continuous through the whole range (which may extend past +-pi) and a
  // limit overshoot is never mistaken for the opposite limit.
  // Well inside its range a joint's exact angle does not matter to ODE (no
  // limit row either way), so the atan2 is spent only near a limit.
  void update_limit_angles() {
    for (const Limit& l : limits) {
      const Pose& p = poses[l.parent];
      const Pose& c = poses[l.child];
      const double cos_rel = c.c * p.c + c.s * p.s, sin_rel = c.s * p.c - c.c * p.s;
      const double cos_from_mid = cos_rel * l.cos_mid + sin_rel * l.sin_mid;
      double angle = l.mid_rad;
      if (!(cos_from_mid > l.cos_half + 1e-9)) {
        angle += std::remainder(std::atan2(sin_rel, cos_rel) - l.mid_rad, 2 * M_PI);
      }
      dJointSetAMotorAngle(l.motor, 0, angle);
    }
  }

  Vec2 world_point(std::size_t body, const Vec2& rel) const {
    const Pose& p = poses[body];
    return {p.x + p.c * rel.x() - p.s * rel.y(), p.y + p.s * rel.x() + p.c * rel.y()};
  }

  void read_poses() {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const dReal* pos = dBodyGetPosition(bodies[i]);
      const dReal* r = dBodyGetRotation(bodies[i]);
      poses[i] = {pos[0], pos[1], r[0], r[4]};
    }
  }

  path::PathGeometry path_of(const MuscleRuntime& m) const {
    const Vec2 o = world_point(m.origin_body, m.origin_local);
    const Vec2 i = world_point(m.insertion_body, m.insertion_local);
    if (!m.wrapped) return path::straight(o, i);
    return path::cylinder_wrap(o, i, world_point(m.wrap_body, m.wrap_local), m.radius_m,
                               m.direction);
  }

  ~Impl() {
    if (contacts) dJointGroupDestroy(contacts);
    if (world) {
      dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
      dWorldDestroy(world);  // destroys bodies and joints
    }
    if (threading) dThreadingFreeImplementation(threading);
  }
};

SimWorld::SimWorld(const CompiledModel& model, const WorldOptions& options)
    : impl_(std::make_unique<Impl>()) {
  prepare_ode_for_this_thread();
  Impl& w = *impl_;
  w.dt = options.dt_s > 0 ? options.dt_s : model.world.dt_s;
  w.muscles_enabled = options.muscles_enabled;
  w.world = dWorldCreate();
  // Its own threading implementation: ODE 0.16 crashes when worlds in
  // different threads share the default one.
  w.threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(w.world, dThreadingImplementationGetFunctions(w.threading),
                                       w.threading);
  dWorldSetGravity(w.world, 0, -model.world.gravity_m_s2, 0);
  w.gravity_m_s2 = model.world.gravity_m_s2;
  dWorldSetERP(w.world, model.world.erp);
  dWorldSetCFM(w.world, model.world.cfm);
  dWorldSetAutoDisableFlag(w.world, 0);
  w.contacts = dJointGroupCreate(0);

  const std::size_t n = model.segments.size();
  w.bodies.resize(n);
  w.com_local.resize(n);
  w.poses.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Segment& s = model.segments[i];
    dBodyID b = dBodyCreate(w.world);
    dMass mass;
    dMassSetParameters(&mass, s.mass_kg, 0, 0, 0, s.inertia_kg_m2, s.inertia_kg_m2,
                       s.inertia_kg_m2, 0, 0, 0);
    dBodySetMass(b, &mass);
    dBodySetPosition(b, s.initial_com_m.x(), s.initial_com_m.y(), 0);
    dMatrix3 r;
    dRFromAxisAndAngle(r, 0, 0, 1, s.initial_angle_rad);
    dBodySetRotation(b, r);
    const double k = options.start_speed_factor;
    dBodySetLinearVel(b, k * s.initial_velocity_m_s.x(), k * s.initial_velocity_m_s.y(), 0);
    dBodySetAngularVel(b, 0, 0, k * s.initial_angular_velocity_rad_s);
    w.bodies[i] = b;
    w.com_local[i] = s.com_m;
    if (options.hold_trunk && i == model.trunk.value) {
      dJointID hold = dJointCreateFixed(w.world, nullptr);
      dJointAttach(hold, b, nullptr);
      dJointSetFixed(hold);
    }
  }
  w.read_poses();

  // Each joint is a ball joint plus a one-axis angular motor that carries
  // the limits. In the plane this is exactly a hinge about z with limits,
  // at 3 constraint rows instead of the hinge's 5 (plus one row only while
  // a limit is hit). dWorldStep's dense solve costs about rows^3, so this
  // halves the step cost. No plane constraint is needed either: every force
  // and velocity has z = 0 and the inertia tensors are diagonal, so the
  // out-of-plane rows of the solve are exactly zero and the motion stays in
  // z = 0 to the bit (tests/sim measures the drift).
  for (const Joint& j : model.joints) {
    const std::size_t p = j.parent.value, c = j.child.value;
    dJointID ball = dJointCreateBall(w.world, nullptr);
    dJointAttach(ball, w.bodies[p], w.bodies[c]);
    const Vec2 anchor = w.world_point(c, -w.com_local[c]);  // child's proximal end
    dJointSetBallAnchor(ball, anchor.x(), anchor.y(), 0);
    if (model.start_state) {
      // A captured state carries the solver's small joint gaps: attach the
      // joint to each body where the model says, not where the gap puts it.
      // (ODE's dJointSetBallAnchor2 takes body 2's anchor in its own frame.)
      const Vec2 on_parent = w.world_point(p, j.anchor_in_parent_m - w.com_local[p]);
      dJointSetBallAnchor(ball, on_parent.x(), on_parent.y(), 0);
      dJointSetBallAnchor2(ball, -w.com_local[c].x(), -w.com_local[c].y(), 0);
    }
    dJointID motor = dJointCreateAMotor(w.world, nullptr);
    dJointAttach(motor, w.bodies[p], w.bodies[c]);
    dJointSetAMotorMode(motor, dAMotorUser);
    dJointSetAMotorNumAxes(motor, 1);
    // ODE's angle rate along an axis is (parent - child) angular velocity
    // . axis; axis -z makes it child - parent, the model's joint angle.
    dJointSetAMotorAxis(motor, 0, 0, 0, 0, -1);
    dJointSetAMotorParam(motor, dParamFMax, 0);  // limits only, no motor
    // Set hi first: ODE ignores a lo stop above the current hi stop.
    dJointSetAMotorParam(motor, dParamHiStop, j.hi_rad);
    dJointSetAMotorParam(motor, dParamLoStop, j.lo_rad);
    const double mid = 0.5 * (j.lo_rad + j.hi_rad), half = 0.5 * (j.hi_rad - j.lo_rad);
    w.limits.push_back({motor, p, c, mid, std::cos(mid), std::sin(mid), std::cos(half)});
  }
  w.update_limit_angles();

  for (const Contact& c : model.contacts)
    w.contact_points.push_back({c.segment.value, c.point_m - w.com_local[c.segment.value], false});
  const double k = model.world.contact_stiffness_n_m, damping = model.world.contact_damping_n_s_m;
  w.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM | dContactMu2 |
                   dContactFDir1;
  w.surface.mu = model.world.friction;
  w.surface.mu2 = 0;  // with fdir1 = world x only the in-plane friction row is added
  w.surface.soft_erp = w.dt * k / (w.dt * k + damping);
  w.surface.soft_cfm = 1.0 / (w.dt * k + damping);

  for (const Muscle& m : model.muscles) {
    MuscleRuntime r;
    r.params = muscle::make_params(m.fmax_n, m.fibre_length_m, m.tendon_length_m,
                                   m.vmax_fibre_lengths_per_s, m.serial_strain_at_fmax,
                                   m.parallel_strain_at_fmax, m.curvature_k);
    r.origin_body = m.origin.segment.value;
    r.insertion_body = m.insertion.segment.value;
    r.origin_local = m.origin.point_m - w.com_local[r.origin_body];
    r.insertion_local = m.insertion.point_m - w.com_local[r.insertion_body];
    if (m.wrap) {
      r.wrapped = true;
      r.wrap_body = m.wrap->segment.value;
      r.wrap_local = m.wrap->centre_m - w.com_local[r.wrap_body];
      r.radius_m = m.wrap->radius_m;
      r.direction = m.wrap->direction;
    }
    r.kinetics = m.activation_kinetics;
    const path::PathGeometry g = w.path_of(r);
    r.length_m = g.length_m;
    if (g.status == path::PathStatus::kInvalid) {
      // No defined length: start as if the path were straight.
      r.length_m = path::straight(w.world_point(r.origin_body, r.origin_local),
                                  w.world_point(r.insertion_body, r.insertion_local))
                       .length_m;
    }
    if (model.start_state && !model.start_state->muscles.empty()) {
      // Continue a captured motion: the first step's path velocity is the
      // captured one (scaled with the body velocities).
      const MuscleStart& ms = model.start_state->muscles[w.muscles.size()];
      r.ce_length_m = ms.ce_length_m;
      r.length_m -= options.start_speed_factor * ms.path_velocity_m_s * w.dt;
      r.active = r.kinetics ? ms.activation : 0.0;
    } else {
      r.ce_length_m = muscle::initial_state(r.params, r.length_m, 0.0).ce_length_m;
      r.active = r.kinetics ? 0.001 : 0.0;
    }
    w.muscles.push_back(r);
  }
}

SimWorld::~SimWorld() = default;

StepReport SimWorld::step(const std::vector<double>& excitations) {
  Impl& w = *impl_;
  StepReport report;
  w.read_poses();
  w.update_limit_angles();
  if (w.muscles_enabled) {
    for (std::size_t i = 0; i < w.muscles.size(); ++i) {
      MuscleRuntime& m = w.muscles[i];
      const path::PathGeometry g = w.path_of(m);
      if (g.status == path::PathStatus::kInvalid) {
        m.tension_n = 0;  // docs/physics.md section 3: no force, length unchanged
        continue;
      }
      const double u = std::clamp(excitations[i], 0.0, 1.0);
      m.active = m.kinetics ? muscle::activation_step(m.active, u, w.dt) : u;
      const double ldot = (g.length_m - m.length_m) / w.dt;
      const muscle::MuscleStep r =
          muscle::step(m.params, m.ce_length_m, g.length_m, ldot, m.active, w.dt);
      m.length_m = g.length_m;
      m.ce_length_m = r.ce_length_m;
      m.tension_n = r.tension_n;
      report.metabolic_energy_j += muscle::metabolic_power_w(m.params, m.active, r.ce_velocity_m_s) * w.dt;
      report.mechanical_energy_j += -r.tension_n * ldot * w.dt;
      if (r.tension_n != 0) {
        const double t = r.tension_n;
        const Vec2 o = w.world_point(m.origin_body, m.origin_local);
        const Vec2 in = w.world_point(m.insertion_body, m.insertion_local);
        dBodyAddForceAtPos(w.bodies[m.origin_body], t * g.origin_dir.x(), t * g.origin_dir.y(), 0,
                           o.x(), o.y(), 0);
        dBodyAddForceAtPos(w.bodies[m.insertion_body], t * g.insertion_dir.x(),
                           t * g.insertion_dir.y(), 0, in.x(), in.y(), 0);
        if (g.status == path::PathStatus::kWrapped) {
          const Vec2 c = w.world_point(m.wrap_body, m.wrap_local);
          dBodyAddForceAtPos(w.bodies[m.wrap_body], t * g.cylinder_dir.x(),
                             t * g.cylinder_dir.y(), 0, c.x(), c.y(), 0);
        }
      }
    }
  }
  dJointGroupEmpty(w.contacts);
  for (ContactRuntime& c : w.contact_points) {
    const Vec2 p = w.world_point(c.body, c.local);
    c.active = p.y() < 0;
    if (!c.active) continue;
    dContact contact{};
    contact.surface = w.surface;
    contact.geom.pos[0] = p.x();
    contact.geom.pos[1] = p.y();
    contact.geom.pos[2] = 0;
    contact.geom.normal[1] = 1;  // ground normal +y, from ground into body
    contact.geom.depth = -p.y();
    contact.fdir1[0] = 1;
    dJointID j = dJointCreateContact(w.world, w.contacts, &contact);
    dJointAttach(j, w.bodies[c.body], nullptr);
  }
  dWorldStep(w.world, w.dt);
  ++w.steps;
  report.solver_trouble = take_solver_trouble(&report.solver_message);
  return report;
}

double SimWorld::dt_s() const { return impl_->dt; }
double SimWorld::time_s() const { return static_cast<double>(impl_->steps) * impl_->dt; }
std::size_t SimWorld::steps() const { return impl_->steps; }

Vec2 SimWorld::com_m(SegmentIndex s) const {
  const dReal* p = dBodyGetPosition(impl_->bodies[s.value]);
  return {p[0], p[1]};
}

double SimWorld::angle_rad(SegmentIndex s) const {
  const dReal* r = dBodyGetRotation(impl_->bodies[s.value]);
  return std::atan2(r[4], r[0]);
}

Vec2 SimWorld::velocity_m_s(SegmentIndex s) const {
  const dReal* v = dBodyGetLinearVel(impl_->bodies[s.value]);
  return {v[0], v[1]};
}

Vec2 SimWorld::point_m(SegmentIndex s, const Vec2& in_segment_m) const {
  const dReal* p = dBodyGetPosition(impl_->bodies[s.value]);
  const dReal* r = dBodyGetRotation(impl_->bodies[s.value]);
  const Vec2 rel = in_segment_m - impl_->com_local[s.value];
  return {p[0] + r[0] * rel.x() - r[4] * rel.y(), p[1] + r[4] * rel.x() + r[0] * rel.y()};
}

bool SimWorld::contact_active(ContactIndex c) const { return impl_->contact_points[c.value].active; }
double SimWorld::tension_n(MuscleIndex m) const { return impl_->muscles[m.value].tension_n; }
double SimWorld::path_length_m(MuscleIndex m) const { return impl_->muscles[m.value].length_m; }
double SimWorld::ce_length_m(MuscleIndex m) const { return impl_->muscles[m.value].ce_length_m; }

double SimWorld::out_of_plane_m() const {
  double worst = 0;
  for (dBodyID b : impl_->bodies) worst = std::max(worst, std::fabs(dBodyGetPosition(b)[2]));
  return worst;
}

double SimWorld::tilt_rad() const {
  // The body z axis is column 2 of its rotation; its x and y components are
  // the sine of the tilt. One asin for the worst body keeps this cheap
  // enough to check every step.
  double worst_sq = 0;
  for (dBodyID b : impl_->bodies) {
    const dReal* r = dBodyGetRotation(b);
    worst_sq = std::max(worst_sq, r[2] * r[2] + r[6] * r[6]);
  }
  return std::asin(std::min(1.0, std::sqrt(worst_sq)));
}

double SimWorld::body_energy_j() const {
  double e = 0;
  for (dBodyID b : impl_->bodies) {
    dMass m;
    dBodyGetMass(b, &m);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    const dReal* p = dBodyGetPosition(b);
    // Planar motion: the pitch inertia (I33) is the only one that spins.
    e += 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1]) + 0.5 * m.I[10] * w[2] * w[2] + m.mass * impl_->gravity_m_s2 * p[1];
  }
  return e;
}

StartState SimWorld::capture_state() {
  Impl& w = *impl_;
  w.read_poses();
  StartState s;
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    const SegmentIndex seg(i);
    const dReal* omega = dBodyGetAngularVel(w.bodies[i]);
    s.bodies.push_back({com_m(seg), angle_rad(seg), velocity_m_s(seg), omega[2]});
  }
  for (const MuscleRuntime& m : w.muscles) {
    const path::PathGeometry g = w.path_of(m);
    const double length = g.status == path::PathStatus::kInvalid ? m.length_m : g.length_m;
    s.muscles.push_back({m.ce_length_m, (length - m.length_m) / w.dt, m.kinetics ? m.active : 0.0});
  }
  return s;
}

bool SimWorld::state_finite() const {
  for (dBodyID b : impl_->bodies) {
    const dReal* p = dBodyGetPosition(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* a = dBodyGetAngularVel(b);
    const dReal* q = dBodyGetQuaternion(b);
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(p[k]) || !std::isfinite(v[k]) || !std::isfinite(a[k])) return false;
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(q[k])) return false;
  }
  return true;
}

}  // namespace strider::sim
