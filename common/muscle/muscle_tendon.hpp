#pragma once
// Minetti & Alexander (1997) muscle with a linear serial (tendon) and a linear
// parallel elastic element, solved in closed form each step: the backward-
// difference equilibrium is one quadratic per branch (concentric, eccentric)
// and parallel-element state, tried in a fixed order, with a static fallback
// (docs/model-format.md names the muscle parameters). Pure functions, no ODE,
// no allocation, no exceptions.
//
// Sign convention: lengths in m, velocities in m/s with lengthening positive
// (shortening v < 0), forces in N (tension positive), power in W, energy in J.
//
// Preconditions shared by every function taking MuscleParams: the params come
// from make_params() (or had update_derived() called after the last change of
// a primary field), with f0_n > 0, vmax_m_s > 0, curvature_k > 0 and != 1,
// tendon_slack_m > 0, k_se_n_m > 0, fibre_slack_m > 0, k_pe_n_m >= 0. These
// are validated once by the model loader, not here.
//
// Where this file deliberately differs from docs/physics.md (all differences are
// at rounding level or outside what the reference defines):
//  * Consistency tolerance 1e-10 is absolute, in SI units, on each check:
//    v <= 1e-10 m/s (concentric) or v >= -1e-10 m/s (eccentric),
//    F_ce >= -1e-10 N, x - s_pe >= -1e-10 m (PE taut) or <= 1e-10 m (slack).
//  * Cancellation-free arithmetic: the tendon extension L - s_se - x- is formed
//    by subtracting the larger of s_se and x- first (both subtractions are then
//    exact by Sterbenz's lemma in normal use), forces are formed from that
//    extension and u = x - x- rather than from x, and each quadratic root is
//    taken in the form that avoids cancellation. The reference forms
//    k_se (L - x - s_se) from x directly, whose rounding error k_se ulp(L) can
//    exceed the 1e-10 N tolerance for large, stiff muscles (so the reference
//    may pick the fallback at random when a = 0); here it stays at ulp(F).
//  * Candidates that the checks would certainly reject are skipped without
//    computing their square root (see muscle_tendon.cpp for the proofs); the
//    accepted candidate is the same as when all four are tried in order.
//  * The fallback and start-up solves are written in terms of x - s_pe and the
//    extension L - s_se - s_pe, and report F_ce as a F0 g (fallback, clipped
//    at 0) or a F0 (start-up), which equal F_se - F_pe algebraically.
//  * With a = 0 the exact F_ce of a closed-form candidate is 0, so rounding
//    can still fail the absolute F_ce check for very large forces; that state
//    then takes the fallback, which at a = 0 is the static passive balance
//    (kept as in the reference; 6 of 200000 random test states).
//  * Start-up with s_se < 0 (3.0's "tendon takes up the slack") is not
//    supported; InitialFibreLength is the caller's business.
//  * Stored energies are 0 for a slack element (docs/physics.md 2.4's 1/2 k (l - s)^2
//    would count a compressed tendon or PE as storing energy).
//  * activation_step clips the excitation to [0, 1] before use.

namespace strider::muscle {

// Quantities derived from the primary fields, cached so that step() needs no
// division except 1/dt. Filled by update_derived(); valid == false makes every
// function compute them on the fly (correct, only slower).
struct MuscleDerived {
  bool valid = false;
  double kvmax_m_s = 0;          // K vmax
  double ecc_num = 0;            // 13.608 + 0.8 K
  double g_conc_at_vmax = 0;     // concentric g evaluated at +vmax = 2K/(K-1) (< 0 for K < 1)
  double k_taut_n_m = 0;         // k_se + k_pe
  double inv_k_taut = 0;         // 1 / (k_se + k_pe)
  double inv_k_se = 0;           // 1 / k_se
  double four_k_taut = 0;        // 4 (k_se + k_pe)
  double four_k_se = 0;          // 4 k_se
  double inv_two_k_taut = 0;     // 1 / (2 (k_se + k_pe))
  double inv_two_k_se = 0;       // 1 / (2 k_se)
  double ecc_taut = 0;           // 7.56 (k_se + k_pe)
  double ecc_slack = 0;          // 7.56 k_se
  double four_ecc_taut = 0;      // 4 * 7.56 (k_se + k_pe)
  double four_ecc_slack = 0;     // 4 * 7.56 k_se
  double inv_two_ecc_taut = 0;   // 1 / (2 * 7.56 (k_se + k_pe))
  double inv_two_ecc_slack = 0;  // 1 / (2 * 7.56 k_se)
  double inv_vmax = 0;           // 1 / vmax
  double f0_vmax_w = 0;          // F0 vmax
};

struct MuscleParams {
  double f0_n = 0;              // isometric force F0
  double vmax_m_s = 0;          // maximum shortening speed (fibre length x factor)
  double curvature_k = 0.17;    // Minetti-Alexander K
  double tendon_slack_m = 0;    // s_se
  double k_se_n_m = 0;          // tendon stiffness F0 / (strain_se s_se)
  double fibre_slack_m = 0;     // s_pe = fibre length
  double k_pe_n_m = 0;          // parallel stiffness F0 / (strain_pe s_pe)
  MuscleDerived derived{};      // cache; see update_derived()
};

// Recomputes p.derived from the primary fields; call after changing any.
void update_derived(MuscleParams& p) noexcept;

// All arguments > 0 (serial/parallel strain: strain of that element at F0).
// Returns params with derived quantities filled in.
MuscleParams make_params(double f0_n, double fibre_length_m, double tendon_length_m,
                         double vmax_fibre_lengths_per_s, double serial_strain_at_fmax,
                         double parallel_strain_at_fmax, double curvature_k);

// g(v): force-velocity factor, concentric (v <= 0) and eccentric (v > 0)
// branches. g(0) = 1, g(-vmax) = 0, g(vmax) = 1.8, g -> 1.8 + 0.8 K / 7.56 as
// v -> +inf; continuous and increasing. No clamping: g < 0 for v < -vmax.
double force_velocity(double v_m_s, double vmax_m_s, double curvature_k) noexcept;

// Which solution a step used: closed-form candidates 1-4 in the order of
// docs/physics.md 2.4, 5 = fallback, 0 = start-up isometric solve.
enum class Branch { kStartup = 0, kTautConcentric = 1, kTautEccentric = 2,
                    kSlackConcentric = 3, kSlackEccentric = 4, kFallback = 5 };

struct MuscleStep {
  double tension_n = 0;        // F_se, the force sent to the bodies
  double ce_length_m = 0;      // x, the new contractile element length
  double ce_velocity_m_s = 0;  // v ((x - x-)/dt; the fallback reports +-vmax or 0)
  double f_ce_n = 0;
  double f_pe_n = 0;
  Branch branch = Branch::kStartup;
};

// Start-up: isometric balance at path length L (docs/physics.md 2.4, "Start-up"):
// F_ce = a F0 exactly, v = 0. With a = 0 this is the passive equilibrium.
// Precondition: activation in [0, 1].
MuscleStep initial_state(const MuscleParams& p, double path_length_m, double activation) noexcept;

// One step: new path length L, its rate Ldot (used only by the fallback),
// previous CE length x-, active state a in [0,1], step 0 < dt < 1 s.
// Cost: about 11 ns per call (one or two square roots and divisions).
// Closed-form branches have F_ce >= -1e-10 N and unclamped v; the fallback
// clips F_se and F_ce at 0.
MuscleStep step(const MuscleParams& p, double prev_ce_length_m, double path_length_m,
                double path_velocity_m_s, double activation, double dt_s) noexcept;

// First-order activation kinetics (docs/physics.md 2.5): explicit Euler of
// da/dt = (u - a)(c1 u + c2), c2 = 1/tau_deact, c1 = 1/tau_act - 1/tau_deact,
// floor 0.001. Excitation u is clipped to [0, 1]. Precondition: 0 < dt_s <
// both time constants (then a stays <= 1).
struct ActivationTimes {
  double activation_s = 0.079765;
  double deactivation_s = 0.08972;
};
double activation_step(double active_state, double excitation, double dt_s,
                       const ActivationTimes& times = {}) noexcept;

// Without kinetics the active state is the excitation clipped to [0, 1].
double activation_direct(double excitation) noexcept;

// Metabolic power (docs/physics.md 2.6), W: a F0 vmax sigma(r) with
// r = -v/vmax clipped to [-1, 1].
double metabolic_power_w(const MuscleParams& p, double activation, double ce_velocity_m_s) noexcept;

// Energies stored in the elastic elements, J; 0 when the element is slack.
double tendon_energy_j(const MuscleParams& p, double path_length_m, double ce_length_m) noexcept;
double parallel_energy_j(const MuscleParams& p, double ce_length_m) noexcept;

}  // namespace strider::muscle
