#include "common/sim/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "common/core/exact_number.hpp"
#include "common/genome/controller.hpp"
#include "common/model/plausibility_limits.hpp"
#include "common/sim/sim_world.hpp"

namespace strider::sim {
namespace {

std::string fmt(double v, const char* f = "%.4g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct Probe {
  SegmentIndex segment;
  Vec2 point = Vec2::Zero();
};

void record_frame(const SimWorld& world, const std::vector<Probe>& probes, KinematicsTrace& trace) {
  KinematicsFrame f;
  f.time_s = world.time_s();
  f.values.reserve(2 * probes.size());
  for (const Probe& p : probes) {
    const Vec2 w = world.point_m(p.segment, p.point);
    f.values.push_back(w.x());
    f.values.push_back(w.y());
  }
  trace.frames.push_back(std::move(f));
}

// The largest rate at which the muscles could add energy to the bodies (W):
// a contractile element's power a F0 g(v) |v| is at most F0 v_max when
// shortening (g <= 1, |v| <= v_max) and negative when lengthening.
double muscle_power_cap_w(const CompiledModel& model) {
  double p = 0;
  for (const Muscle& m : model.muscles) p += m.fmax_n * m.vmax_fibre_lengths_per_s * m.fibre_length_m;
  return p;
}

// Elastic energy the muscle-tendon units hold at tension T (J): tendon and
// parallel element in series carry at most T each.
double elastic_energy_cap_j(const Muscle& m, double tension_n) {
  const double k_se = m.fmax_n / (m.serial_strain_at_fmax * m.tendon_length_m);
  const double k_pe = m.fmax_n / (m.parallel_strain_at_fmax * m.fibre_length_m);
  return 0.5 * tension_n * tension_n * (1.0 / k_se + 1.0 / k_pe);
}

// Energy the bodies may gain before the state counts as implausible:
// twice what the muscles could supply (their power cap over the elapsed
// time plus the elastic energy they held at the start), plus the start
// kinetic energy and the work of lifting the whole body by one leg length as
// room for contact springs and constraint stabilisation.
constexpr double kEnergyGuardMargin = 2.0;

Result<EvaluationResult> evaluate_once(const CompiledModel& model, const genome::Controller& controller,
                                       const EvaluationOptions& options, double start_speed_factor) {
  WorldOptions wo;
  wo.dt_s = options.dt_s;
  wo.muscles_enabled = options.muscles_enabled;
  wo.start_speed_factor = start_speed_factor;
  SimWorld world(model, wo);
  const double dt = world.dt_s();
  const double limit = options.time_limit_s > 0 ? options.time_limit_s : model.world.time_limit_s;
  const auto total_steps = static_cast<std::size_t>(std::llround(limit / dt));
  const SegmentIndex trunk = model.trunk;
  const double x_start = world.com_m(trunk).x();
  const double trunk_angle0 = world.angle_rad(trunk);

  // Ends of the segments that must not touch the ground.
  std::vector<Probe> forbidden;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    const Segment& s = model.segments[i];
    if (s.role == SegmentRole::kFoot) continue;
    forbidden.push_back({SegmentIndex(i), Vec2::Zero()});
    forbidden.push_back({SegmentIndex(i), Vec2(s.length_m, 0)});
  }
  // Feet and their contacts, for the duty factor.
  std::vector<std::vector<ContactIndex>> feet;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    if (model.segments[i].role != SegmentRole::kFoot) continue;
    std::vector<ContactIndex> cs;
    for (std::size_t c = 0; c < model.contacts.size(); ++c)
      if (model.contacts[c].segment.value == i) cs.push_back(ContactIndex(c));
    feet.push_back(std::move(cs));
  }

  EvaluationResult r;
  std::vector<Probe> probes;
  std::size_t frame_every = 0;
  if (options.kinematics_interval_s > 0) {
    for (const Joint& j : model.joints) {
      probes.push_back({j.child, Vec2::Zero()});
      r.kinematics.columns.push_back(j.name + "_x");
      r.kinematics.columns.push_back(j.name + "_y");
    }
    for (const Contact& c : model.contacts) {
      probes.push_back({c.segment, c.point_m});
      r.kinematics.columns.push_back(c.name + "_x");
      r.kinematics.columns.push_back(c.name + "_y");
    }
    const Segment& t = model.segment(trunk);
    probes.push_back({trunk, t.com_m});
    probes.push_back({trunk, Vec2(t.length_m, 0)});
    probes.push_back({trunk, Vec2::Zero()});
    for (const char* n : {"trunk_com", "trunk_front", "trunk_rear"}) {
      r.kinematics.columns.push_back(std::string(n) + "_x");
      r.kinematics.columns.push_back(std::string(n) + "_y");
    }
    frame_every = std::max<std::size_t>(1, static_cast<std::size_t>(
                                               std::llround(options.kinematics_interval_s / dt)));
    record_frame(world, probes, r.kinematics);
  }

  const double cycle = controller.cycle_time_s();
  const double phase0 = controller.start_phase();
  // A run started part-way into a cycle counts whole cycles from its first boundary.
  bool partial_first = phase0 > 0;
  double from_x = x_start, from_t = 0;
  const std::size_t capture_step =
      options.capture_at_cycle > 0
          ? static_cast<std::size_t>(std::llround((static_cast<double>(options.capture_at_cycle) - phase0) * cycle / dt))
          : 0;
  std::vector<double> excitation(model.muscles.size(), 0.0);
  std::vector<double> loaded_s(feet.size(), 0.0), loaded_cycle_s(feet.size(), 0.0);
  double x_prev = x_start, t_prev = 0;
  double boundary_x = x_start, boundary_t = 0;
  std::size_t cycles = 0;      // whole cycles completed
  std::size_t boundaries = 0;  // cycle boundaries crossed
  double last_finite_x = x_start;
  bool stopped_nan = false;
  const double energy0 = world.body_energy_j();
  double kinetic0 = 0;
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    const Segment& s = model.segments[i];
    const Vec2 v = world.velocity_m_s(SegmentIndex(i));
    kinetic0 += 0.5 * s.mass_kg * v.squaredNorm() +
                0.5 * s.inertia_kg_m2 * std::pow(start_speed_factor * s.initial_angular_velocity_rad_s, 2);
  }
  const double power_cap = options.muscles_enabled ? muscle_power_cap_w(model) : 0.0;
  const double slack = kinetic0 + model.total_mass_kg * model.world.gravity_m_s2 * model.leg_length_m;
  double elastic0 = 0;  // set after the first step, from the start tensions

  for (std::size_t n = 0; n < total_steps; ++n) {
    const std::size_t period = controller.period(static_cast<double>(n) * dt);
    for (std::size_t m = 0; m < excitation.size(); ++m) excitation[m] = controller.excitation(m, period);
    const StepReport step = world.step(excitation);
    r.metabolic_energy_j += step.metabolic_energy_j;
    r.mechanical_energy_j += step.mechanical_energy_j;
    for (std::size_t f = 0; f < feet.size(); ++f) {
      bool loaded = false;
      for (ContactIndex c : feet[f]) loaded = loaded || world.contact_active(c);
      if (loaded) loaded_cycle_s[f] += dt;
    }

    const double t = world.time_s();
    std::string reason;
    bool finite = world.state_finite();
    if (n == 0 && options.muscles_enabled)
      for (std::size_t m = 0; m < model.muscles.size(); ++m)
        elastic0 += elastic_energy_cap_j(model.muscles[m], world.tension_n(MuscleIndex(m)));
    if (finite) {
      const double bound = kEnergyGuardMargin * (power_cap * t + elastic0) + slack;
      const double gained = world.body_energy_j() - energy0;
      r.energy_guard_ratio = std::max(r.energy_guard_ratio, gained / bound);
      if (!(gained <= bound)) {
        finite = false;
        r.diverged_reason = "implausible state at t = " + fmt(t) + " s: the bodies gained " + fmt(gained) +
                            " J, more than the bound of " + fmt(bound) + " J the muscles could supply";
      }
    } else {
      r.diverged_reason = "non-finite body state at t = " + fmt(t) + " s";
    }
    if (!finite) {
      reason = r.diverged_reason;
    } else {
      const Vec2 com = world.com_m(trunk);
      last_finite_x = com.x();
      const double pitch = std::remainder(world.angle_rad(trunk) - trunk_angle0, 2 * std::numbers::pi);
      r.max_out_of_plane_m = std::max(r.max_out_of_plane_m, world.out_of_plane_m());
      r.max_tilt_rad = std::max(r.max_tilt_rad, world.tilt_rad());
      // Whole cycle boundaries crossed in this step (x interpolated).
      while (t >= (static_cast<double>(boundaries + 1) - phase0) * cycle) {
        const double tb = (static_cast<double>(boundaries + 1) - phase0) * cycle;
        const double a = (tb - t_prev) / (t - t_prev);
        boundary_x = x_prev + a * (com.x() - x_prev);
        boundary_t = tb;
        ++boundaries;
        for (std::size_t f = 0; f < feet.size(); ++f) {
          if (!partial_first) loaded_s[f] += loaded_cycle_s[f];
          loaded_cycle_s[f] = 0;
        }
        if (partial_first) {
          partial_first = false;
          from_x = boundary_x;
          from_t = boundary_t;
        } else {
          ++cycles;
        }
      }
      x_prev = com.x();
      t_prev = t;
      if (r.fell) {
        // Already fallen (early termination off): only finiteness matters now.
      } else if (step.solver_trouble) {
        reason = "solver trouble: " + step.solver_message;
      } else if (com.y() < model.fall.min_trunk_com_height_m) {
        reason = "trunk centre of mass at height " + fmt(com.y()) + " m, below the bound " +
                 fmt(model.fall.min_trunk_com_height_m) + " m";
      } else if (std::fabs(pitch) > model.fall.max_trunk_pitch_rad) {
        reason = "trunk pitched " + fmt(pitch, "%.3f") + " rad from its start angle, beyond the bound " +
                 fmt(model.fall.max_trunk_pitch_rad) + " rad";
      } else {
        for (const Probe& p : forbidden) {
          if (world.point_m(p.segment, p.point).y() < 0) {
            reason = "segment " + model.segment(p.segment).name + " touched the ground";
            break;
          }
        }
        // A fibre no longer than zero: the joint has folded past anything
        // the muscle allows (the model has no force-length limit to stop
        // it), a collapse, so it ends the gait as a fall does.
        for (std::size_t m = 0; reason.empty() && options.muscles_enabled && m < model.muscles.size(); ++m)
          if (const double x = world.ce_length_m(MuscleIndex(m)); !(x > 0))
            reason = "muscle " + model.muscles[m].name + " collapsed: its contractile element is " + fmt(x) +
                     " m long";
      }
    }
    if (capture_step > 0 && world.steps() == capture_step && finite && reason.empty() && !r.fell) {
      // The phase the controller will be at for the next step, as it computes it.
      const double c = static_cast<double>(world.steps()) * dt / cycle + phase0;
      r.captured = world.capture_state();
      r.captured->phase = std::clamp(c - std::floor(c), 0.0, std::nextafter(1.0, 0.0));
      r.captured_time_s = t;
    }
    if (frame_every && (world.steps() % frame_every == 0) && finite)
      record_frame(world, probes, r.kinematics);
    if (!reason.empty() && !r.fell) {
      r.fell = true;
      r.fall_time_s = t;
      r.fall_reason = reason;
    }
    if (!finite) {
      stopped_nan = true;
      break;
    }
    if (r.fell && options.early_termination) break;
  }
  if (frame_every && !stopped_nan && world.steps() % frame_every != 0)
    record_frame(world, probes, r.kinematics);

  r.diverged = stopped_nan;
  r.steps = world.steps();
  r.duration_s = world.time_s();
  r.distance_m = (stopped_nan ? last_finite_x : world.com_m(trunk).x()) - x_start;
  const double penalty = r.fell ? model.evaluation.fall_penalty_fraction * model.trunk_speed_m_s * limit : 0.0;
  r.fitness = (stopped_nan ? std::min(0.0, r.distance_m) : r.distance_m) - penalty;
  r.start_speed_factor = start_speed_factor;
  r.dt_s = dt;
  r.whole_cycles = cycles;
  r.cycle_time_s = cycle;
  r.leg_length_m = model.leg_length_m;
  const double span_t = cycles > 0 ? boundary_t - from_t : r.duration_s;
  const double span_x = cycles > 0 ? boundary_x - from_x : r.distance_m;
  r.speed_m_s = span_t > 0 ? span_x / span_t : 0;
  r.stride_length_m = r.speed_m_s * cycle;
  r.relative_stride = r.leg_length_m > 0 ? r.stride_length_m / r.leg_length_m : 0;
  const double g = model.world.gravity_m_s2;
  r.froude = (g > 0 && r.leg_length_m > 0) ? r.speed_m_s * r.speed_m_s / (g * r.leg_length_m) : 0;
  if (!feet.empty() && span_t > 0) {
    double sum = 0;
    for (std::size_t f = 0; f < feet.size(); ++f)
      sum += (cycles > 0 ? loaded_s[f] : loaded_cycle_s[f]) / span_t;
    r.duty_factor = sum / static_cast<double>(feet.size());
  }
  r.cost_of_transport_j_kg_m =
      r.distance_m > 0 && model.total_mass_kg > 0 ? r.metabolic_energy_j / (model.total_mass_kg * r.distance_m) : 0;
  return r;
}

}  // namespace

Result<EvaluationResult> evaluate(const CompiledModel& model, const genome::Genome& genes,
                                  const EvaluationOptions& options, const std::string& genome_source) {
  const genome::GenomeLayout layout(model);
  if (Diagnostics d = layout.check(genes, genome_source); !d.empty()) return d;
  const genome::Controller controller(model, genes);
  const std::vector<double>& speeds =
      options.start_speed_factors.empty() ? model.evaluation.start_speed_factors : options.start_speed_factors;
  const std::vector<double>& steps =
      options.step_factors.empty() ? model.evaluation.step_factors : options.step_factors;
  const double dt = options.dt_s > 0 ? options.dt_s : model.world.dt_s;
  // The loader bounds the model's own step count; a step or time limit
  // given here (strider simulate --dt) must not make the run endless either.
  const double limit = options.time_limit_s > 0 ? options.time_limit_s : model.world.time_limit_s;
  double total_steps = 0;
  for (const double step : steps) total_steps += limit / (dt * step);
  total_steps *= static_cast<double>(speeds.size());
  if (!(total_steps <= limits::kMaxStepsPerEvaluation))
    return Diagnostics{Diagnostic{model.source_file, 0, "evaluation", "",
                                  "would simulate " + fmt(total_steps) + " steps (time limit " + fmt(limit) +
                                      " s, step " + fmt(dt) + " s), more than the maximum " +
                                      fmt(limits::kMaxStepsPerEvaluation) +
                                      " (docs/model-format.md \"Plausibility limits\")"}};
  std::optional<EvaluationResult> worst;
  for (const double step : steps) {
    EvaluationOptions o = options;
    o.dt_s = dt * step;
    for (const double speed : speeds) {
      Result<EvaluationResult> one = evaluate_once(model, controller, o, speed);
      if (!one.ok()) return one;
      // The worst distance decides; ties keep the earlier run.
      if (!worst || one.value().fitness < worst->fitness) worst = std::move(one).value();
    }
  }
  worst->runs = speeds.size() * steps.size();
  return *worst;
}

std::string kinematics_csv(const KinematicsTrace& trace) {
  std::string out = "time_s";
  for (const auto& c : trace.columns) out += "," + c;
  out += '\n';
  for (const auto& f : trace.frames) {
    out += exact_number(f.time_s);
    for (double v : f.values) out += "," + exact_number(v);
    out += '\n';
  }
  return out;
}

}  // namespace strider::sim
