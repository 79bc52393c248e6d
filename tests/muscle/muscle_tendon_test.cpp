#include "common/muscle/muscle_tendon.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace strider::muscle {
namespace {

// The example muscle of docs/model-format.md.
constexpr double kF0 = 6000, kFibre = 0.1, kTendon = 0.18, kVmaxFactor = 8, kStrainSe = 0.06,
                 kStrainPe = 0.6, kK = 0.17;

MuscleParams example() {
  return make_params(kF0, kFibre, kTendon, kVmaxFactor, kStrainSe, kStrainPe, kK);
}

TEST(MakeParams, DerivesStiffnessAndSpeed) {
  const MuscleParams p = example();
  EXPECT_DOUBLE_EQ(p.vmax_m_s, 0.8);
  EXPECT_DOUBLE_EQ(p.k_se_n_m, kF0 / (kStrainSe * kTendon));
  EXPECT_DOUBLE_EQ(p.k_pe_n_m, kF0 / (kStrainPe * kFibre));
  EXPECT_DOUBLE_EQ(p.fibre_slack_m, kFibre);
  EXPECT_DOUBLE_EQ(p.tendon_slack_m, kTendon);
  EXPECT_TRUE(p.derived.valid);
  EXPECT_DOUBLE_EQ(p.derived.g_conc_at_vmax, 2 * kK / (kK - 1));
}

TEST(ForceVelocity, FixedPoints) {
  const double vmax = 0.8;
  EXPECT_EQ(force_velocity(0.0, vmax, kK), 1.0);
  EXPECT_EQ(force_velocity(-vmax, vmax, kK), 0.0);
  EXPECT_NEAR(force_velocity(vmax, vmax, kK), 1.8, 1e-15);
  // Hand value: s = vmax/2 gives (1 - 1/2) / (1 + 1/(2K)) = K / (2K + 1).
  EXPECT_NEAR(force_velocity(-vmax / 2, vmax, kK), kK / (2 * kK + 1), 1e-15);
}

TEST(ForceVelocity, ContinuousAtZero) {
  const double vmax = 0.8;
  for (double h : {1e-6, 1e-9, 1e-12}) {
    EXPECT_NEAR(force_velocity(-h, vmax, kK), 1.0, 20 * h / (kK * vmax)) << h;
    EXPECT_NEAR(force_velocity(h, vmax, kK), 1.0, 20 * h / (kK * vmax)) << h;
    EXPECT_LT(force_velocity(-h, vmax, kK), 1.0);
    EXPECT_GT(force_velocity(h, vmax, kK), 1.0);
  }
}

TEST(ForceVelocity, MonotoneIncreasing) {
  const double vmax = 0.8;
  double prev = force_velocity(-3 * vmax, vmax, kK);
  for (int i = 1; i <= 20000; ++i) {
    const double v = -3 * vmax + i * (23 * vmax / 20000.0);
    const double g = force_velocity(v, vmax, kK);
    ASSERT_GT(g, prev) << v;
    prev = g;
  }
}

TEST(ForceVelocity, EccentricAsymptote) {
  const double vmax = 0.8, limit = 1.8 + 0.8 * kK / 7.56;
  EXPECT_NEAR(force_velocity(1e9, vmax, kK), limit, 1e-9);
  EXPECT_LT(force_velocity(1e3, vmax, kK), limit);
  EXPECT_GT(force_velocity(1e3, vmax, kK), force_velocity(10 * vmax, vmax, kK));
  // Beyond -vmax the concentric branch is negative, bounded by -K.
  EXPECT_LT(force_velocity(-2 * vmax, vmax, kK), 0.0);
  EXPECT_GT(force_velocity(-1e9, vmax, kK), -kK);
}

TEST(InitialState, FullActivationPeSlackGivesF0) {
  const MuscleParams p = example();
  const double x = 0.95 * kFibre;
  const double l = x + kTendon + kF0 / p.k_se_n_m;
  const MuscleStep s = initial_state(p, l, 1.0);
  EXPECT_EQ(s.branch, Branch::kStartup);
  EXPECT_NEAR(s.ce_length_m, x, 1e-15);
  EXPECT_DOUBLE_EQ(s.tension_n, kF0);
  EXPECT_DOUBLE_EQ(s.f_ce_n, kF0);
  EXPECT_EQ(s.f_pe_n, 0.0);
  EXPECT_EQ(s.ce_velocity_m_s, 0.0);

  // Holding L fixed, the CE stays at rest and the tension at F0.
  double x_prev = s.ce_length_m;
  for (int i = 0; i < 1000; ++i) {
    const MuscleStep r = step(p, x_prev, l, 0.0, 1.0, 1e-4);
    ASSERT_EQ(r.branch, Branch::kSlackConcentric) << i;
    ASSERT_NEAR(r.tension_n, kF0, 1e-9) << i;
    ASSERT_NEAR(r.ce_velocity_m_s, 0.0, 1e-12) << i;
    x_prev = r.ce_length_m;
  }
  EXPECT_NEAR(x_prev, x, 1e-15);
}

TEST(InitialState, FullActivationPeTaut) {
  const MuscleParams p = example();
  const double x = 1.1 * kFibre;
  const double f_pe = p.k_pe_n_m * 0.1 * kFibre;
  const double l = x + kTendon + (kF0 + f_pe) / p.k_se_n_m;
  const MuscleStep s = initial_state(p, l, 1.0);
  EXPECT_NEAR(s.ce_length_m, x, 1e-15);
  EXPECT_NEAR(s.tension_n, kF0 + f_pe, 1e-9);
  EXPECT_NEAR(s.f_pe_n, f_pe, 1e-9);
  EXPECT_NEAR(s.f_ce_n, kF0, 1e-9);
  const MuscleStep r = step(p, s.ce_length_m, l, 0.0, 1.0, 1e-4);
  EXPECT_EQ(r.branch, Branch::kTautConcentric);
  EXPECT_NEAR(r.tension_n, kF0 + f_pe, 1e-9);
}

TEST(InitialState, PassiveEquilibrium) {
  const MuscleParams p = example();
  const double ext = 0.01;  // L - s_se - s_pe
  const double l = kFibre + kTendon + ext;
  const MuscleStep s = initial_state(p, l, 0.0);
  // k_se (ext - y) = k_pe y
  const double y = p.k_se_n_m * ext / (p.k_se_n_m + p.k_pe_n_m);
  EXPECT_NEAR(s.ce_length_m, kFibre + y, 1e-15);
  EXPECT_NEAR(s.tension_n, p.k_pe_n_m * y, 1e-9);
  EXPECT_NEAR(s.f_pe_n, s.tension_n, 1e-9);
  EXPECT_NEAR(s.f_ce_n, 0.0, 1e-9);
  // Slack MTU: no force at all, tendon at its slack length.
  const MuscleStep slack = initial_state(p, kFibre + kTendon - 0.01, 0.0);
  EXPECT_EQ(slack.tension_n, 0.0);
  EXPECT_EQ(slack.f_pe_n, 0.0);
  EXPECT_NEAR(slack.ce_length_m, kFibre - 0.01, 1e-15);
}

TEST(Energy, PassiveStretchStoresHalfKxSquared) {
  const MuscleParams p = example();
  const double x = kFibre + 0.01, l = x + kTendon + 0.002;
  EXPECT_NEAR(tendon_energy_j(p, l, x), 0.5 * p.k_se_n_m * 0.002 * 0.002, 1e-12);
  EXPECT_NEAR(parallel_energy_j(p, x), 0.5 * p.k_pe_n_m * 0.01 * 0.01, 1e-12);
  // Slack elements store nothing.
  EXPECT_EQ(tendon_energy_j(p, kFibre + kTendon - 0.001, kFibre), 0.0);
  EXPECT_EQ(parallel_energy_j(p, kFibre - 0.001), 0.0);
  // At the passive equilibrium the energies match the force: F^2 / (2k).
  const MuscleStep s = initial_state(p, kFibre + kTendon + 0.01, 0.0);
  EXPECT_NEAR(tendon_energy_j(p, kFibre + kTendon + 0.01, s.ce_length_m),
              s.tension_n * s.tension_n / (2 * p.k_se_n_m), 1e-9);
  EXPECT_NEAR(parallel_energy_j(p, s.ce_length_m), s.f_pe_n * s.f_pe_n / (2 * p.k_pe_n_m),
              1e-9);
}

TEST(Step, BranchesForSimpleMotions) {
  const MuscleParams p = example();
  const double dt = 1e-4;
  const double x_taut = 1.1 * kFibre, x_slack = 0.9 * kFibre;
  // Shortening path, PE taut: concentric; lengthening: eccentric.
  const double l_iso_taut = x_taut + kTendon + (kF0 + p.k_pe_n_m * 0.1 * kFibre) / p.k_se_n_m;
  EXPECT_EQ(step(p, x_taut, l_iso_taut - 1e-5, -0.1, 1.0, dt).branch, Branch::kTautConcentric);
  EXPECT_EQ(step(p, x_taut, l_iso_taut + 1e-5, 0.1, 1.0, dt).branch, Branch::kTautEccentric);
  const double l_iso_slack = x_slack + kTendon + kF0 / p.k_se_n_m;
  EXPECT_EQ(step(p, x_slack, l_iso_slack - 1e-5, -0.1, 1.0, dt).branch,
            Branch::kSlackConcentric);
  EXPECT_EQ(step(p, x_slack, l_iso_slack + 1e-5, 0.1, 1.0, dt).branch, Branch::kSlackEccentric);
  // Lengthening that stays in the concentric g is impossible: eccentric force > F0.
  const MuscleStep ecc = step(p, x_taut, l_iso_taut + 1e-5, 0.1, 1.0, dt);
  EXPECT_GT(ecc.ce_velocity_m_s, 0.0);
  EXPECT_GT(ecc.f_ce_n, kF0);
  EXPECT_NEAR(ecc.f_ce_n, kF0 * force_velocity(ecc.ce_velocity_m_s, p.vmax_m_s, kK), 1e-6);
}

TEST(Step, ParamsWithoutDerivedCacheGiveSameResult) {
  const MuscleParams p = example();
  MuscleParams raw = p;
  raw.derived = MuscleDerived{};
  const MuscleStep a = step(p, 0.105, 0.105 + kTendon + 0.009, 0.3, 0.7, 2e-4);
  const MuscleStep b = step(raw, 0.105, 0.105 + kTendon + 0.009, 0.3, 0.7, 2e-4);
  EXPECT_EQ(a.branch, b.branch);
  EXPECT_EQ(a.tension_n, b.tension_n);
  EXPECT_EQ(a.ce_length_m, b.ce_length_m);
  EXPECT_EQ(metabolic_power_w(p, 0.7, -0.2), metabolic_power_w(raw, 0.7, -0.2));
}

// docs/physics.md 2.4 (5), written literally.
struct Fallback {
  double x, f_se, f_ce;
};
Fallback fallback_formula(const MuscleParams& p, double l, double l_dot, double a) {
  double vf = 0;
  if (l_dot > p.vmax_m_s) vf = p.vmax_m_s;
  if (l_dot < -p.vmax_m_s) vf = -p.vmax_m_s;
  const double k = p.curvature_k, vmax = p.vmax_m_s;
  const double g = k * (vmax + vf) / (k * vmax - vf);
  const double ag = a * p.f0_n * g;
  double x = (p.k_se_n_m * (l - p.tendon_slack_m) + p.k_pe_n_m * p.fibre_slack_m - ag) /
             (p.k_se_n_m + p.k_pe_n_m);
  if (x <= p.fibre_slack_m) x = l - p.tendon_slack_m - ag / p.k_se_n_m;
  const double f_se = p.k_se_n_m * (l - x - p.tendon_slack_m);
  const double f_pe = x > p.fibre_slack_m ? p.k_pe_n_m * (x - p.fibre_slack_m) : 0.0;
  return {x, std::max(f_se, 0.0), std::max(f_se - f_pe, 0.0)};
}

TEST(Step, FallbackWhenTendonGoesSlackFasterThanVmax) {
  const MuscleParams p = example();
  const double x0 = 0.95 * kFibre;
  const double l0 = x0 + kTendon + kF0 / p.k_se_n_m;
  const double l = l0 - 0.02;  // tendon slack by 9 mm: the CE would need ~90 m/s
  const MuscleStep s = step(p, x0, l, -100.0, 1.0, 1e-4);
  ASSERT_EQ(s.branch, Branch::kFallback);
  const Fallback f = fallback_formula(p, l, -100.0, 1.0);
  EXPECT_NEAR(s.ce_length_m, f.x, 1e-15);
  EXPECT_EQ(s.ce_velocity_m_s, -p.vmax_m_s);
  EXPECT_NEAR(s.tension_n, f.f_se, 1e-9);
  EXPECT_NEAR(s.tension_n, 0.0, 1e-9);  // g(-vmax) = 0 and the PE is slack
  EXPECT_NEAR(s.f_ce_n, f.f_ce, 1e-9);
}

TEST(Step, FallbackQuirkFastStretchReducesTension) {
  const MuscleParams p = example();
  // CE far above slack, path a little shorter than x- + s_se: the tendon
  // would have to shorten the CE faster than vmax, so no branch is consistent.
  const double x_prev = 1.3 * kFibre, l = x_prev + kTendon - 0.001, dt = 1e-4;
  const MuscleStep still = step(p, x_prev, l, 0.0, 1.0, dt);
  const MuscleStep fast = step(p, x_prev, l, 2 * p.vmax_m_s, 1.0, dt);
  const MuscleStep shortening = step(p, x_prev, l, -2 * p.vmax_m_s, 1.0, dt);
  ASSERT_EQ(still.branch, Branch::kFallback);
  ASSERT_EQ(fast.branch, Branch::kFallback);
  ASSERT_EQ(shortening.branch, Branch::kFallback);
  for (const auto& [s, ldot] : {std::pair{still, 0.0}, std::pair{fast, 2 * p.vmax_m_s},
                               std::pair{shortening, -2 * p.vmax_m_s}}) {
    const Fallback f = fallback_formula(p, l, ldot, 1.0);
    EXPECT_NEAR(s.ce_length_m, f.x, 1e-15) << ldot;
    EXPECT_NEAR(s.tension_n, f.f_se, 1e-9 * kF0) << ldot;
    EXPECT_NEAR(s.f_ce_n, f.f_ce, 1e-9 * kF0) << ldot;
  }
  // Hand values: ext = L - s_se - s_pe = 0.029 m; at Ldot = 0, g = 1 so
  // F_ce = F0 and y = (k_se ext - F0)/(k_se + k_pe).
  const double y = (p.k_se_n_m * 0.029 - kF0) / (p.k_se_n_m + p.k_pe_n_m);
  EXPECT_NEAR(still.ce_length_m, kFibre + y, 1e-12);
  EXPECT_NEAR(still.f_ce_n, kF0, 1e-6);
  EXPECT_EQ(still.ce_velocity_m_s, 0.0);
  EXPECT_EQ(fast.ce_velocity_m_s, p.vmax_m_s);
  EXPECT_EQ(fast.f_ce_n, 0.0);  // a F0 g_conc(vmax) < 0, clipped
  EXPECT_LT(fast.tension_n, 0.1 * still.tension_n);
  EXPECT_NEAR(shortening.f_ce_n, 0.0, 1e-9);
}

TEST(Activation, RisesWithTauAct) {
  const double dt = 1e-4, tau = 0.079765;
  double a = 0.001;
  const int n = 800;
  for (int i = 0; i < n; ++i) a = activation_step(a, 1.0, dt);
  EXPECT_NEAR(a, 1 - (1 - 0.001) * std::pow(1 - dt / tau, n), 1e-12);
  EXPECT_NEAR(a, 1 - 0.999 * std::exp(-n * dt / tau), 1e-3);
  for (int i = 0; i < 100000; ++i) a = activation_step(a, 1.0, dt);
  EXPECT_LE(a, 1.0);
  EXPECT_NEAR(a, 1.0, 1e-12);
}

TEST(Activation, DecaysWithTauDeactToFloor) {
  const double dt = 1e-4, tau = 0.08972;
  double a = 1.0;
  const int n = 800;
  for (int i = 0; i < n; ++i) a = activation_step(a, 0.0, dt);
  EXPECT_NEAR(a, std::pow(1 - dt / tau, n), 1e-12);
  for (int i = 0; i < 100000; ++i) a = activation_step(a, 0.0, dt);
  EXPECT_EQ(a, 0.001);
  EXPECT_EQ(activation_step(0.0, 0.0, dt), 0.001);
}

TEST(Activation, IntermediateExcitationAndCustomTimes) {
  // da/dt = (u - a)(c1 u + c2), c2 = 1/tau_d, c1 = 1/tau_a - 1/tau_d.
  const ActivationTimes t{0.05, 0.1};
  const double expected = 0.2 + 1e-3 * (0.5 - 0.2) * ((1 / 0.05 - 1 / 0.1) * 0.5 + 1 / 0.1);
  EXPECT_NEAR(activation_step(0.2, 0.5, 1e-3, t), expected, 1e-15);
  EXPECT_NEAR(expected, 0.2045, 1e-15);
  // Excitation is clipped to [0, 1] first.
  EXPECT_EQ(activation_step(0.3, 1.7, 1e-3), activation_step(0.3, 1.0, 1e-3));
  EXPECT_EQ(activation_step(0.3, -0.5, 1e-3), activation_step(0.3, 0.0, 1e-3));
}

TEST(Activation, NoKineticsClips) {
  EXPECT_EQ(activation_direct(0.3), 0.3);
  EXPECT_EQ(activation_direct(1.5), 1.0);
  EXPECT_EQ(activation_direct(-0.2), 0.0);
  EXPECT_EQ(activation_direct(0.0), 0.0);
}

TEST(Metabolic, HandComputedPoints) {
  const MuscleParams p = example();  // F0 vmax = 4800 W
  const double a = 0.5, scale = a * kF0 * 0.8;
  EXPECT_NEAR(metabolic_power_w(p, a, 0.0), scale * 0.054, 1e-12);
  // r = 1 (v = -vmax): 3.02 / 11.03; faster shortening is clipped to r = 1.
  EXPECT_NEAR(metabolic_power_w(p, a, -0.8), scale * 3.02 / 11.03, 1e-12);
  EXPECT_NEAR(metabolic_power_w(p, a, -1.6), scale * 3.02 / 11.03, 1e-12);
  // r = -1 (lengthening at vmax and beyond): 2.008 / 16.57.
  EXPECT_NEAR(metabolic_power_w(p, a, 0.8), scale * 2.008 / 16.57, 1e-12);
  EXPECT_NEAR(metabolic_power_w(p, a, 5.0), scale * 2.008 / 16.57, 1e-12);
  // r = 0.5: 0.922 / 3.43.
  EXPECT_NEAR(metabolic_power_w(p, a, -0.4), scale * 0.922 / 3.43, 1e-12);
  EXPECT_EQ(metabolic_power_w(p, 0.0, -0.4), 0.0);
}

}  // namespace
}  // namespace strider::muscle
