#pragma once
// Minetti & Alexander (1997) muscle with a linear serial (tendon) and a linear
// parallel elastic element, solved in closed form each step as in
// ../shared/reference/physics-notes.md section 2. Pure functions, no ODE.
//
// Sign convention: lengths in m, velocities in m/s with lengthening positive
// (shortening v < 0), forces in N (tension positive), power in W.

namespace strider::muscle {

struct MuscleParams {
  double f0_n = 0;              // isometric force F0
  double vmax_m_s = 0;          // maximum shortening speed (fibre length x factor)
  double curvature_k = 0.17;    // Minetti-Alexander K
  double tendon_slack_m = 0;    // s_se
  double k_se_n_m = 0;          // tendon stiffness F0 / (strain_se s_se)
  double fibre_slack_m = 0;     // s_pe = fibre length
  double k_pe_n_m = 0;          // parallel stiffness F0 / (strain_pe s_pe)
};

MuscleParams make_params(double f0_n, double fibre_length_m, double tendon_length_m,
                         double vmax_fibre_lengths_per_s, double serial_strain_at_fmax,
                         double parallel_strain_at_fmax, double curvature_k);

// g(v): force-velocity factor, concentric (v <= 0) and eccentric (v > 0)
// branches. g(0) = 1, g(-vmax) = 0, g(vmax) = 1.8.
double force_velocity(double v_m_s, double vmax_m_s, double curvature_k);

// Which solution a step used: closed-form candidates 1-4 in the order of
// physics-notes 2.4, 5 = fallback, 0 = start-up isometric solve.
enum class Branch { kStartup = 0, kTautConcentric = 1, kTautEccentric = 2,
                    kSlackConcentric = 3, kSlackEccentric = 4, kFallback = 5 };

struct MuscleStep {
  double tension_n = 0;        // F_se, the force sent to the bodies
  double ce_length_m = 0;      // x, the new contractile element length
  double ce_velocity_m_s = 0;  // v
  double f_ce_n = 0;
  double f_pe_n = 0;
  Branch branch = Branch::kStartup;
};

// Start-up: isometric balance at path length L (physics-notes 2.4, last part).
MuscleStep initial_state(const MuscleParams& p, double path_length_m, double activation);

// One step: new path length L, its rate Ldot, previous CE length x-, active
// state a in [0,1], step dt > 0.
MuscleStep step(const MuscleParams& p, double prev_ce_length_m, double path_length_m,
                double path_velocity_m_s, double activation, double dt_s);

// First-order activation kinetics (physics-notes 2.5): explicit Euler, floor 0.001.
struct ActivationTimes {
  double activation_s = 0.079765;
  double deactivation_s = 0.08972;
};
double activation_step(double active_state, double excitation, double dt_s,
                       const ActivationTimes& times = {});

// Metabolic power (physics-notes 2.6), W.
double metabolic_power_w(const MuscleParams& p, double activation, double ce_velocity_m_s);

// Energies stored in the elastic elements, J.
double tendon_energy_j(const MuscleParams& p, double path_length_m, double ce_length_m);
double parallel_energy_j(const MuscleParams& p, double ce_length_m);

}  // namespace strider::muscle
