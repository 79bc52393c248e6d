#include "common/muscle/muscle_tendon.hpp"

#include <algorithm>
#include <cmath>

namespace strider::muscle {
namespace {

constexpr double kTol = 1e-10;           // consistency tolerance (SI units)
constexpr double kEccDen = 7.56;         // eccentric denominator slope
constexpr double kEccLimit = 1.8;        // g(vmax) in lengthening
constexpr double kActivationFloor = 0.001;

// L - p - q with the larger of p, q subtracted first: when L ~ p + q that first
// difference lies within a factor 2 of the other operand, so both
// subtractions are exact (Sterbenz) and only the result's own rounding is left.
inline double diff3(double l, double p, double q) noexcept {
  return p >= q ? (l - p) - q : (l - q) - p;
}

MuscleDerived compute_derived(const MuscleParams& p) noexcept {
  MuscleDerived d;
  const double k = p.curvature_k;
  const double kt = p.k_se_n_m + p.k_pe_n_m;
  d.kvmax_m_s = k * p.vmax_m_s;
  d.ecc_num = kEccLimit * kEccDen + 0.8 * k;
  d.g_conc_at_vmax = 2.0 * k / (k - 1.0);
  d.k_taut_n_m = kt;
  d.inv_k_taut = 1.0 / kt;
  d.inv_k_se = 1.0 / p.k_se_n_m;
  d.four_k_taut = 4.0 * kt;
  d.four_k_se = 4.0 * p.k_se_n_m;
  d.inv_two_k_taut = 1.0 / (2.0 * kt);
  d.inv_two_k_se = 1.0 / (2.0 * p.k_se_n_m);
  d.ecc_taut = kEccDen * kt;
  d.ecc_slack = kEccDen * p.k_se_n_m;
  d.four_ecc_taut = 4.0 * kEccDen * kt;
  d.four_ecc_slack = 4.0 * kEccDen * p.k_se_n_m;
  d.inv_two_ecc_taut = 1.0 / (2.0 * kEccDen * kt);
  d.inv_two_ecc_slack = 1.0 / (2.0 * kEccDen * p.k_se_n_m);
  d.inv_vmax = 1.0 / p.vmax_m_s;
  d.f0_vmax_w = p.f0_n * p.vmax_m_s;
  d.valid = true;
  return d;
}

// Everything a candidate needs that does not depend on the PE state.
struct StepInputs {
  double ext0_m;     // L - s_se - x-: tendon extension if the CE did not move
  double dpe_m;      // x- - s_pe
  double a_n;        // A = a F0
  double ak_n;       // A K
  double aecc_n;     // A (13.608 + 0.8 K)
  double q_m;        // Q = K vmax dt
  double tol_u_m;    // tolerance on u = x - x- (= 1e-10 m/s * dt)
  double inv_dt;
};

// Concentric root of K_t u^2 - b u + c = 0 (smaller root), c = (E - A) Q.
// Returns false if the candidate is certainly rejected or the discriminant is
// negative. Skip proof: if c > 0 then E > A >= 0, so b = E + K_t Q + A K > 0
// and both roots are positive; the smaller one is 2c/(b + sqrt(D)) >= c/b, so
// c > 2 tol_u b means v > tol and the check v <= tol would fail.
inline bool concentric_root(double e, double kt, double four_kt, double inv_two_kt,
                            const StepInputs& in, double& u) noexcept {
  const double b = e + kt * in.q_m + in.ak_n;
  const double c = (e - in.a_n) * in.q_m;
  if (c > 0.0 && c > 2.0 * in.tol_u_m * b) return false;
  const double disc = b * b - four_kt * c;
  if (!(disc >= 0.0)) return false;
  const double s = std::sqrt(disc);
  // b > 0: the textbook form would cancel; b <= 0 implies c < 0, s > |b|.
  u = b > 0.0 ? 2.0 * c / (b + s) : (b - s) * inv_two_kt;
  return true;
}

// Eccentric root of 7.56 K_t u^2 + b' u + c' = 0 (larger root), c' = (A - E) Q.
// Skip proof: if c' > 0 then E < A, so b' = K_t Q - 7.56 E + A (13.608 + 0.8K)
// > K_t Q + A (6.048 + 0.8 K) > 0 and both roots are negative; the larger one
// is -2c'/(b' + sqrt(D)) <= -c'/b', so c' > 2 tol_u b' means v < -tol.
//
// min_u > 0: the caller needs u >= min_u (PE-taut candidate from x- below
// s_pe). f(u) = 7.56 K_t u^2 + b' u + c' is convex with f(0) = c', so for
// min_u > 0, f(min_u) > 0 means the larger root is below min_u (or there is
// none) and the candidate is rejected without its square root. Rounding in
// f(min_u) moves that decision by ~eps times the lengths involved, far below
// the 1e-10 m margin the caller leaves.
inline bool eccentric_root(double e, double kt, double ecc, double four_ecc, double inv_two_ecc,
                           double min_u, const StepInputs& in, double& u) noexcept {
  const double b = kt * in.q_m - kEccDen * e + in.aecc_n;
  const double c = (in.a_n - e) * in.q_m;
  if (c > 0.0 && c > 2.0 * in.tol_u_m * b) return false;
  if (min_u > 0.0 && (ecc * min_u + b) * min_u + c > 0.0) return false;
  const double disc = b * b - four_ecc * c;
  if (!(disc >= 0.0)) return false;
  const double s = std::sqrt(disc);
  u = b > 0.0 ? -2.0 * c / (b + s) : (s - b) * inv_two_ecc;
  return true;
}

// Forces for a candidate u and its consistency checks (docs/physics.md 2.4):
// the sign of v, x >= s_pe (pe_taut) or x <= s_pe, and F_ce >= 0, each with
// tolerance kTol. Written as !(ok) so that a NaN fails.
inline bool accept(const MuscleParams& p, const StepInputs& in, double u, bool concentric,
                   bool pe_taut, MuscleStep& out) noexcept {
  const double v = u * in.inv_dt;
  if (concentric ? !(v <= kTol) : !(v >= -kTol)) return false;
  const double y = in.dpe_m + u;  // x - s_pe
  if (pe_taut ? !(y >= -kTol) : !(y <= kTol)) return false;
  const double f_se = p.k_se_n_m * (in.ext0_m - u);
  const double f_pe = y > 0.0 ? p.k_pe_n_m * y : 0.0;
  const double f_ce = f_se - f_pe;
  if (!(f_ce >= -kTol)) return false;
  out.tension_n = f_se;
  out.ce_velocity_m_s = v;
  out.f_ce_n = f_ce;
  out.f_pe_n = f_pe;
  return true;
}

MuscleStep step_impl(const MuscleParams& p, const MuscleDerived& d, double x_prev, double l,
                     double l_dot, double a, double dt) noexcept {
  StepInputs in;
  in.ext0_m = diff3(l, p.tendon_slack_m, x_prev);
  in.dpe_m = x_prev - p.fibre_slack_m;
  in.a_n = a * p.f0_n;
  in.ak_n = in.a_n * p.curvature_k;
  in.aecc_n = in.a_n * d.ecc_num;
  in.q_m = d.kvmax_m_s * dt;
  in.tol_u_m = kTol * dt;
  in.inv_dt = 1.0 / dt;

  const double e_slack = p.k_se_n_m * in.ext0_m;
  const double e_taut = e_slack - p.k_pe_n_m * in.dpe_m;
  MuscleStep out;
  double u = 0;

  // (1) PE taut, concentric. u <= tol_u << tol, so x- < s_pe - 2 tol cannot
  // reach x >= s_pe - tol.
  if (in.dpe_m >= -2.0 * kTol &&
      concentric_root(e_taut, d.k_taut_n_m, d.four_k_taut, d.inv_two_k_taut, in, u) &&
      accept(p, in, u, true, true, out)) {
    out.branch = Branch::kTautConcentric;
  // (2) PE taut, eccentric. Needs x >= s_pe - tol: from x- < s_pe the CE must
  // lengthen by at least s_pe - x- - 2 tol.
  } else if (eccentric_root(e_taut, d.k_taut_n_m, d.ecc_taut, d.four_ecc_taut,
                            d.inv_two_ecc_taut, -in.dpe_m - 2.0 * kTol, in, u) &&
             accept(p, in, u, false, true, out)) {
    out.branch = Branch::kTautEccentric;
  // (3) PE slack, concentric.
  } else if (concentric_root(e_slack, p.k_se_n_m, d.four_k_se, d.inv_two_k_se, in, u) &&
             accept(p, in, u, true, false, out)) {
    out.branch = Branch::kSlackConcentric;
  // (4) PE slack, eccentric. u >= -tol_u, so x- > s_pe + 2 tol cannot reach
  // x <= s_pe + tol.
  } else if (in.dpe_m <= 2.0 * kTol &&
             eccentric_root(e_slack, p.k_se_n_m, d.ecc_slack, d.four_ecc_slack,
                            d.inv_two_ecc_slack, 0.0, in, u) &&
             accept(p, in, u, false, false, out)) {
    out.branch = Branch::kSlackEccentric;
  } else {
    // (5) Fallback: static balance at a fixed CE velocity, always with the
    // concentric g (so g(+vmax) = 2K/(K-1) < 0: the quirk of docs/physics.md 2.4).
    double v_f = 0.0, g = 1.0;
    if (l_dot > p.vmax_m_s) {
      v_f = p.vmax_m_s;
      g = d.g_conc_at_vmax;
    } else if (l_dot < -p.vmax_m_s) {
      v_f = -p.vmax_m_s;
      g = 0.0;
    }
    const double ag = in.a_n * g;
    const double ext_pe = diff3(l, p.tendon_slack_m, p.fibre_slack_m);  // L - s_se - s_pe
    double y = (p.k_se_n_m * ext_pe - ag) * d.inv_k_taut;               // x - s_pe
    double f_se = 0, f_pe = 0;
    if (y > 0.0) {
      f_se = p.k_se_n_m * (ext_pe - y);
      f_pe = p.k_pe_n_m * y;
    } else {
      y = ext_pe - ag * d.inv_k_se;
      f_se = ag;  // = k_se (L - x - s_se)
    }
    out.ce_velocity_m_s = v_f;
    out.tension_n = std::max(f_se, 0.0);
    out.f_ce_n = std::max(ag, 0.0);  // = F_se - F_pe in both cases, without the cancellation
    out.f_pe_n = f_pe;
    out.ce_length_m = p.fibre_slack_m + y;
    out.branch = Branch::kFallback;
    return out;
  }
  out.ce_length_m = x_prev + u;
  return out;
}

MuscleStep initial_impl(const MuscleParams& p, const MuscleDerived& d, double l,
                        double a) noexcept {
  const double a_n = a * p.f0_n;
  const double ext_pe = diff3(l, p.tendon_slack_m, p.fibre_slack_m);
  double y = (p.k_se_n_m * ext_pe - a_n) * d.inv_k_taut;
  MuscleStep out;
  if (y > 0.0) {
    out.tension_n = p.k_se_n_m * (ext_pe - y);
    out.f_pe_n = p.k_pe_n_m * y;
  } else {
    y = ext_pe - a_n * d.inv_k_se;
    out.tension_n = a_n;
    out.f_pe_n = 0.0;
  }
  out.f_ce_n = a_n;  // = F_se - F_pe in both cases, without the cancellation
  out.ce_length_m = p.fibre_slack_m + y;
  out.ce_velocity_m_s = 0.0;
  out.branch = Branch::kStartup;
  return out;
}

}  // namespace

void update_derived(MuscleParams& p) noexcept { p.derived = compute_derived(p); }

MuscleParams make_params(double f0_n, double fibre_length_m, double tendon_length_m,
                         double vmax_fibre_lengths_per_s, double serial_strain_at_fmax,
                         double parallel_strain_at_fmax, double curvature_k) {
  MuscleParams p;
  p.f0_n = f0_n;
  p.vmax_m_s = fibre_length_m * vmax_fibre_lengths_per_s;
  p.curvature_k = curvature_k;
  p.tendon_slack_m = tendon_length_m;
  p.k_se_n_m = f0_n / (serial_strain_at_fmax * tendon_length_m);
  p.fibre_slack_m = fibre_length_m;
  p.k_pe_n_m = f0_n / (parallel_strain_at_fmax * fibre_length_m);
  update_derived(p);
  return p;
}

double force_velocity(double v_m_s, double vmax_m_s, double curvature_k) noexcept {
  const double kv = curvature_k * vmax_m_s;
  if (v_m_s <= 0.0) return curvature_k * (vmax_m_s + v_m_s) / (kv - v_m_s);
  return (kv + (kEccLimit * kEccDen + 0.8 * curvature_k) * v_m_s) / (kv + kEccDen * v_m_s);
}

MuscleStep initial_state(const MuscleParams& p, double path_length_m, double activation) noexcept {
  if (p.derived.valid) return initial_impl(p, p.derived, path_length_m, activation);
  return initial_impl(p, compute_derived(p), path_length_m, activation);
}

MuscleStep step(const MuscleParams& p, double prev_ce_length_m, double path_length_m,
                double path_velocity_m_s, double activation, double dt_s) noexcept {
  if (p.derived.valid) {
    return step_impl(p, p.derived, prev_ce_length_m, path_length_m, path_velocity_m_s,
                     activation, dt_s);
  }
  return step_impl(p, compute_derived(p), prev_ce_length_m, path_length_m, path_velocity_m_s,
                   activation, dt_s);
}

double activation_step(double active_state, double excitation, double dt_s,
                       const ActivationTimes& times) noexcept {
  const double u = std::clamp(excitation, 0.0, 1.0);
  const double c2 = 1.0 / times.deactivation_s;
  const double c1 = 1.0 / times.activation_s - c2;
  const double a = active_state + dt_s * (u - active_state) * (c1 * u + c2);
  return std::max(a, kActivationFloor);
}

double activation_direct(double excitation) noexcept { return std::clamp(excitation, 0.0, 1.0); }

double metabolic_power_w(const MuscleParams& p, double activation,
                         double ce_velocity_m_s) noexcept {
  const double inv_vmax = p.derived.valid ? p.derived.inv_vmax : 1.0 / p.vmax_m_s;
  const double f0_vmax = p.derived.valid ? p.derived.f0_vmax_w : p.f0_n * p.vmax_m_s;
  const double r = std::clamp(-ce_velocity_m_s * inv_vmax, -1.0, 1.0);
  // sigma(r) = (0.054 + 0.506 r + 2.46 r^2) / (1 - 1.13 r + 12.8 r^2 - 1.64 r^3)
  const double sigma =
      (0.054 + r * (0.506 + 2.46 * r)) / (1.0 + r * (-1.13 + r * (12.8 - 1.64 * r)));
  return activation * f0_vmax * sigma;
}

double tendon_energy_j(const MuscleParams& p, double path_length_m, double ce_length_m) noexcept {
  const double ext = diff3(path_length_m, p.tendon_slack_m, ce_length_m);
  return ext > 0.0 ? 0.5 * p.k_se_n_m * ext * ext : 0.0;
}

double parallel_energy_j(const MuscleParams& p, double ce_length_m) noexcept {
  const double ext = ce_length_m - p.fibre_slack_m;
  return ext > 0.0 ? 0.5 * p.k_pe_n_m * ext * ext : 0.0;
}

}  // namespace strider::muscle
