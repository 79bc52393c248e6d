// The closed-form step against an independent brute-force solve of the MTU
// equilibrium in long double, over random states.
//
// Reference: the residual R(u) = k_se (L - s_se - x- - u) - F_pe(x- + u)
// - a F0 g(u/dt) is strictly decreasing in u (tendon force falls, PE force and
// g rise), so it has exactly one root; bisection in long double (64-bit
// mantissa) brackets it until the interval cannot be split further.
//
// "Relative error" here, with F_scale = F0 + |k_se (L - s_se - x-)| +
// k_pe |x- - s_pe| (the largest forces that enter the balance, so that
// eps F_scale is the rounding level any double evaluation has):
//   length:   |x - x_ref| / x_ref
//   force:    |F_se - F_ref| / max(|F_ref|, 1e-6 F_scale)
//   velocity: |v - v_ref| / max(|v_ref|, 1e-6 F_scale / ((k_se + k_pe) dt)),
//             i.e. u = x - x- relative to max(|u|, 1e-6 F_scale / (k_se + k_pe))
// each required <= 1e-9. The force error with the floor 1e-6 F0 instead is
// printed too: it exceeds 1e-9 only where F_scale >> F0 (a passive MTU
// stretched far beyond its equilibrium, F_ref ~ 0) and the error is a few ulp
// of F_scale. States that the step solves by the fallback (5) are
// checked against the fallback formula evaluated literally in long double, and
// the reference root must show why no closed-form branch exists: its CE force
// a F0 g(v_ref) is negative (v_ref < -vmax) or zero (a = 0, within rounding).
#include "common/core/rng.hpp"
#include "common/muscle/muscle_tendon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace strider::muscle {
namespace {

using ld = long double;

ld g_ref(ld v, ld vmax, ld k) {
  if (v <= 0) return k * (vmax + v) / (k * vmax - v);
  return (k * vmax + (ld(13.608) + ld(0.8) * k) * v) / (k * vmax + ld(7.56) * v);
}

struct Reference {
  ld u, x, f_se, v;
};

Reference solve_reference(const MuscleParams& p, double x_prev, double l, double a, double dt) {
  const ld kse = p.k_se_n_m, kpe = p.k_pe_n_m, spe = p.fibre_slack_m;
  const ld ext0 = ld(l) - ld(p.tendon_slack_m) - ld(x_prev);  // exact in long double
  const ld dpe = ld(x_prev) - spe;
  const ld big_a = ld(a) * ld(p.f0_n), vmax = p.vmax_m_s, k = p.curvature_k;
  auto residual = [&](ld u) {
    const ld y = dpe + u;
    const ld fpe = y > 0 ? kpe * y : 0;
    return kse * (ext0 - u) - fpe - big_a * g_ref(u / ld(dt), vmax, k);
  };
  ld lo = std::min(-dpe, ext0 - 2 * big_a / kse) - 1;  // R(lo) > 0
  ld hi = std::max(-dpe, ext0 + big_a * k / kse) + 1;  // R(hi) < 0
  for (int i = 0; i < 400; ++i) {
    const ld mid = (lo + hi) / 2;
    if (mid <= lo || mid >= hi) break;
    (residual(mid) > 0 ? lo : hi) = mid;
  }
  const ld u = (lo + hi) / 2;
  return {u, ld(x_prev) + u, kse * (ext0 - u), u / ld(dt)};
}

struct FallbackRef {
  ld x, f_se, f_ce, v;
};

FallbackRef fallback_reference(const MuscleParams& p, double l, double l_dot, double a) {
  const ld vmax = p.vmax_m_s, k = p.curvature_k;
  ld vf = 0;
  if (l_dot > p.vmax_m_s) vf = vmax;
  if (l_dot < -p.vmax_m_s) vf = -vmax;
  const ld g = k * (vmax + vf) / (k * vmax - vf);  // concentric form for all three
  const ld ag = ld(a) * ld(p.f0_n) * g;
  const ld kse = p.k_se_n_m, kpe = p.k_pe_n_m, sse = p.tendon_slack_m, spe = p.fibre_slack_m;
  ld x = (kse * (ld(l) - sse) + kpe * spe - ag) / (kse + kpe);
  if (x <= spe) x = ld(l) - sse - ag / kse;
  const ld f_se = kse * (ld(l) - x - sse);
  const ld f_pe = x > spe ? kpe * (x - spe) : 0;
  return {x, std::max(f_se, ld(0)), std::max(f_se - f_pe, ld(0)), vf};
}

// docs/physics.md 2.4 taken literally: all four candidates in order, no skips,
// in long double; returns the accepted branch (5 = none consistent).
int literal_branch(const MuscleParams& p, double x_prev, double l, double a, double dt) {
  const ld tol = 1e-10L, q = ld(p.curvature_k) * ld(p.vmax_m_s) * ld(dt);
  const ld big_a = ld(a) * ld(p.f0_n), k = p.curvature_k;
  const ld kse = p.k_se_n_m, kpe = p.k_pe_n_m, sse = p.tendon_slack_m, spe = p.fibre_slack_m;
  for (int cand = 1; cand <= 4; ++cand) {
    const bool taut = cand <= 2, conc = cand % 2 == 1;
    const ld kt = taut ? kse + kpe : kse;
    const ld e = kse * (ld(l) - sse - ld(x_prev)) - (taut ? kpe * (ld(x_prev) - spe) : 0);
    ld u;
    if (conc) {
      const ld b = e + kt * q + big_a * k, c = (e - big_a) * q, disc = b * b - 4 * kt * c;
      if (disc < 0) continue;
      u = b > 0 ? 2 * c / (b + std::sqrt(disc)) : (b - std::sqrt(disc)) / (2 * kt);
    } else {
      const ld al = ld(7.56) * kt;
      const ld b = kt * q - ld(7.56) * e + big_a * (ld(13.608) + ld(0.8) * k);
      const ld c = (big_a - e) * q, disc = b * b - 4 * al * c;
      if (disc < 0) continue;
      u = b > 0 ? -2 * c / (b + std::sqrt(disc)) : (std::sqrt(disc) - b) / (2 * al);
    }
    const ld x = ld(x_prev) + u, v = u / ld(dt);
    const ld f_se = kse * (ld(l) - x - sse), f_pe = x > spe ? kpe * (x - spe) : 0;
    const bool ok = (conc ? v <= tol : v >= -tol) && f_se - f_pe >= -tol &&
                    (taut ? x >= spe - tol : x <= spe + tol);
    if (ok) return cand;
  }
  return 5;
}

double log_uniform(Rng& rng, double lo, double hi) {
  return std::exp(rng.uniform(std::log(lo), std::log(hi)));
}

TEST(BruteForce, ClosedFormMatchesLongDoubleRootSolve) {
  Rng rng(20240611);
  constexpr int kStates = 200000;
  std::array<long, 6> count{};
  long boundary_mismatch = 0, fallback_zero_activation = 0;
  double max_rel_x = 0, max_rel_f = 0, max_rel_v = 0, max_rel_f_f0 = 0;
  long over_f0_floor = 0, literal_mismatch = 0;
  double max_fb_x = 0, max_fb_f = 0;
  for (int i = 0; i < kStates; ++i) {
    // Parameters spanning Compsognathus to Tyrannosaurus muscles.
    const double f0 = log_uniform(rng, 3.0, 2e5);
    const double fibre = log_uniform(rng, 0.01, 0.6);
    const double tendon = log_uniform(rng, 0.005, 1.6);
    const MuscleParams p = make_params(f0, fibre, tendon, rng.uniform(2, 15),
                                       rng.uniform(0.02, 0.12), rng.uniform(0.2, 1.5),
                                       rng.uniform(0.1, 0.5));
    const double dt = log_uniform(rng, 1e-5, 1e-3);
    const double pick = rng.uniform01();
    const double a = pick < 0.15 ? 0.0 : pick < 0.3 ? 1.0 : pick < 0.35 ? 0.001 : rng.uniform01();
    // Previous CE length: around the PE slack length, sometimes very close.
    const double x_prev = rng.uniform01() < 0.1 ? fibre * (1 + rng.uniform(-1e-4, 1e-4))
                                                : fibre * rng.uniform(0.6, 1.4);
    // Path length from a target CE velocity (including beyond -vmax, which
    // makes the fallback), or drawn freely.
    double l;
    if (rng.uniform01() < 0.85) {
      const double which = rng.uniform01();
      const double v_t = which < 0.1 ? p.vmax_m_s * rng.uniform(-1e-6, 1e-6)
                                     : p.vmax_m_s * rng.uniform(-1.3, 1.3);
      const double x_t = x_prev + v_t * dt;
      const double f_pe = x_t > fibre ? p.k_pe_n_m * (x_t - fibre) : 0.0;
      const double f_t = f_pe + a * f0 * force_velocity(v_t, p.vmax_m_s, p.curvature_k);
      l = x_t + tendon + f_t / p.k_se_n_m;
    } else {
      l = x_prev + tendon * rng.uniform(0.97, 1.12);
    }
    const double l_dot = p.vmax_m_s * rng.uniform(-2.0, 2.0);

    const MuscleStep s = step(p, x_prev, l, l_dot, a, dt);
    const Reference r = solve_reference(p, x_prev, l, a, dt);
    ++count[static_cast<int>(s.branch)];
    ASSERT_NE(s.branch, Branch::kStartup);
    // Same candidate as trying all four in order, except where a check sits
    // within rounding of its tolerance.
    if (literal_branch(p, x_prev, l, a, dt) != static_cast<int>(s.branch)) {
      const ld f_ce_ref = ld(a) * ld(f0) * g_ref(r.v, p.vmax_m_s, p.curvature_k);
      const bool near = std::fabs(r.x - ld(fibre)) <= 1e-9L * fibre ||
                        std::fabs(r.v) <= 1e-9L * p.vmax_m_s || std::fabs(f_ce_ref) <= 1e-9L * f0;
      ASSERT_TRUE(near) << "state " << i << ": literal order disagrees, branch "
                        << int(s.branch) << " vs " << literal_branch(p, x_prev, l, a, dt);
      ++literal_mismatch;
    }
    if (s.branch == Branch::kFallback) {
      const ld f_ce_root = ld(a) * ld(f0) * g_ref(r.v, p.vmax_m_s, p.curvature_k);
      ASSERT_LE(f_ce_root, 1e-9L * f0) << "state " << i << ": consistent root exists";
      if (a == 0) ++fallback_zero_activation;
      const FallbackRef fb = fallback_reference(p, l, l_dot, a);
      const double ex = double(std::fabs(ld(s.ce_length_m) - fb.x) / fb.x);
      const double ef = double(std::fabs(ld(s.tension_n) - fb.f_se) /
                               std::max(fb.f_se, ld(1e-6) * f0));
      const double ec = double(std::fabs(ld(s.f_ce_n) - fb.f_ce) /
                               std::max(fb.f_ce, ld(1e-6) * f0));
      max_fb_x = std::max(max_fb_x, ex);
      max_fb_f = std::max({max_fb_f, ef, ec});
      ASSERT_LE(ex, 1e-9) << "state " << i;
      ASSERT_LE(ef, 1e-9) << "state " << i;
      ASSERT_LE(ec, 1e-9) << "state " << i;
      ASSERT_EQ(ld(s.ce_velocity_m_s), fb.v) << "state " << i;
      continue;
    }
    const ld f_scale = ld(f0) + std::fabs(ld(p.k_se_n_m) * (ld(l) - ld(tendon) - ld(x_prev))) +
                       ld(p.k_pe_n_m) * std::fabs(ld(x_prev) - ld(fibre));
    const ld v_floor = ld(1e-6) * f_scale / (ld(p.k_se_n_m + p.k_pe_n_m) * ld(dt));
    const ld df = std::fabs(ld(s.tension_n) - r.f_se);
    const double ex = double(std::fabs(ld(s.ce_length_m) - r.x) / r.x);
    const double ef = double(df / std::max(std::fabs(r.f_se), ld(1e-6) * f_scale));
    const double ev =
        double(std::fabs(ld(s.ce_velocity_m_s) - r.v) / std::max(std::fabs(r.v), v_floor));
    const double ef_f0 = double(df / std::max(std::fabs(r.f_se), ld(1e-6) * f0));
    max_rel_x = std::max(max_rel_x, ex);
    max_rel_f = std::max(max_rel_f, ef);
    max_rel_v = std::max(max_rel_v, ev);
    max_rel_f_f0 = std::max(max_rel_f_f0, ef_f0);
    if (ef_f0 > 1e-9) ++over_f0_floor;
    ASSERT_LE(ex, 1e-9) << "state " << i;
    ASSERT_LE(ef, 1e-9) << "state " << i;
    ASSERT_LE(ev, 1e-9) << "state " << i;
    // The branch must fit the reference root, except within a hair of a
    // boundary where the tolerance lets an earlier candidate in.
    const bool taut = r.x >= ld(fibre), conc = r.v <= 0;
    const Branch expected = taut ? (conc ? Branch::kTautConcentric : Branch::kTautEccentric)
                                 : (conc ? Branch::kSlackConcentric : Branch::kSlackEccentric);
    if (s.branch != expected) {
      const bool near = std::fabs(r.x - ld(fibre)) <= 1e-9L * fibre ||
                        std::fabs(r.v) <= 1e-9L * p.vmax_m_s;
      ASSERT_TRUE(near) << "state " << i << " branch " << int(s.branch);
      ++boundary_mismatch;
    }
  }
  std::printf("branch counts over %d states: taut-conc %ld, taut-ecc %ld, slack-conc %ld, "
              "slack-ecc %ld, fallback %ld (of which a = 0: %ld)\n",
              kStates, count[1], count[2], count[3], count[4], count[5],
              fallback_zero_activation);
  std::printf("max relative error, closed form: x %.3g, F_se %.3g, v %.3g; "
              "fallback: x %.3g, F %.3g; boundary branch ties %ld\n",
              max_rel_x, max_rel_f, max_rel_v, max_fb_x, max_fb_f, boundary_mismatch);
  std::printf("force error with floor 1e-6 F0 instead of 1e-6 F_scale: max %.3g, "
              "%ld states above 1e-9\n", max_rel_f_f0, over_f0_floor);
  std::printf("branch differs from the literal all-four-in-order solve in %ld states "
              "(all at a tolerance boundary)\n", literal_mismatch);
  EXPECT_LE(literal_mismatch, kStates / 10000);
  // Every branch must have been exercised substantially.
  for (int b = 1; b <= 5; ++b) EXPECT_GT(count[b], kStates / 100) << "branch " << b;
}

}  // namespace
}  // namespace strider::muscle
