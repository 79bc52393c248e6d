#include "server/opt/cmaes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "common/objective/synthetic_objective.hpp"
#include "tests/opt/optimizer_checks.hpp"

namespace strider::opt {
namespace {

using namespace testing;  // strider::opt::testing

Cmaes make(const CmaesParams& p, std::uint64_t seed, std::vector<GeneBound> bounds = synthetic_genome_bounds()) {
  auto es = Cmaes::create(p, std::move(bounds), seed);
  EXPECT_TRUE(es.ok()) << to_string(es.errors());
  return std::move(es).value();
}

const SyntheticObjective& objective(const char* name) {
  static const SyntheticObjective sphere = SyntheticObjective::by_name("sphere").value();
  static const SyntheticObjective rastrigin = SyntheticObjective::by_name("rastrigin").value();
  return std::string_view(name) == "sphere" ? sphere : rastrigin;
}

double sphere(const std::vector<double>& g) { return objective("sphere").fitness(g); }
double rastrigin61(const std::vector<double>& g) { return objective("rastrigin").fitness(g); }
double flat(const std::vector<double>&) { return 1.0; }

// Classic Rastrigin on [-5.12, 5.12]^n, its minimum moved off-centre to
// x_i = 1 + 0.37 i; maximised as -f, optimum 0.
double shifted_rastrigin(const std::vector<double>& x) {
  double f = 10.0 * static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double z = x[i] - (1.0 + 0.37 * static_cast<double>(i));
    f += z * z - 10.0 * std::cos(2.0 * std::numbers::pi * z);
  }
  return -f;
}

// Runs until done() or until the best reaches `target`; returns the number
// of evaluations at which it did (-1: never within the budget).
long long evaluations_to_reach(Optimizer& opt, Fitness f, double target, long long budget) {
  for (;;) {
    for (int i : opt.pending()) {
      (void)opt.tell(i, f(opt.ask()[static_cast<std::size_t>(i)].genes));
      if (opt.best()->fitness >= target) return opt.evaluations();
    }
    if (opt.done() || opt.evaluations() >= budget) return -1;
    if (!opt.advance().ok()) return -1;
  }
}

CmaesParams single_run(int max_generations = 100000) {
  CmaesParams p;
  p.max_generations = max_generations;
  p.max_restarts = 0;
  return p;
}

// Two genes in [-1, 3]: population 6, where a flat fitness soon restarts the
// search.
Cmaes make_two_genes(int max_generations, int max_restarts, std::uint64_t seed) {
  CmaesParams p;
  p.max_generations = max_generations;
  p.max_restarts = max_restarts;
  return make(p, seed, std::vector<GeneBound>(2, GeneBound{-1.0, 3.0}));
}

TEST(Cmaes, FirstGenerationHasTheDefaultPopulationInsideTheBounds) {
  auto es = make(CmaesParams{}, 1);
  EXPECT_EQ(es.kind(), "cmaes");
  EXPECT_EQ(es.generation(), 0);
  ASSERT_EQ(es.ask().size(), 16u);  // 4 + floor(3 ln 61)
  EXPECT_EQ(es.pending().size(), 16u);
  EXPECT_EQ(es.sigma(), 0.3);
  EXPECT_EQ(es.covariance(), Eigen::MatrixXd::Identity(61, 61));
  expect_unevaluated_within(es, synthetic_genome_bounds());
  for (int i = 0; i < 61; ++i) {
    EXPECT_GE(es.mean()[i], 0.0);
    EXPECT_LE(es.mean()[i], 1.0);
  }
  EXPECT_FALSE(es.summary());
  EXPECT_FALSE(es.best());
  EXPECT_FALSE(es.done());
}

TEST(Cmaes, EveryGenerationStaysInBoundsAndTheMeanInTheBox) {
  CmaesParams p = single_run(50);
  p.sigma0_fraction = 5.0;  // steps far beyond the box
  for (BoundaryMode mode : {BoundaryMode::reflect, BoundaryMode::clamp}) {
    p.boundary = mode;
    auto es = make(p, 2);
    int on_bound = 0;
    for (int g = 0; g < 10; ++g) {
      evaluate(es, sphere);
      ASSERT_TRUE(es.advance().ok());
      ASSERT_NO_FATAL_FAILURE(assert_within(es, synthetic_genome_bounds(), &on_bound));
      ASSERT_GE(es.mean().minCoeff(), 0.0);
      ASSERT_LE(es.mean().maxCoeff(), 1.0);
    }
    // Clamping puts many genes exactly on a bound; reflection hardly any.
    if (mode == BoundaryMode::clamp) EXPECT_GT(on_bound, 1000);
    else EXPECT_LT(on_bound, 10);
  }
}

TEST(Cmaes, SphereConvergesToNearZero) {
  // 61 genes, default population 16, no restart: -1e-10 (every gene within
  // about 1e-6 of the optimum, in units of its range) in under 8,000
  // evaluations (measured 7,424 with reflection and 7,536 with clamping).
  for (BoundaryMode mode : {BoundaryMode::reflect, BoundaryMode::clamp}) {
    CmaesParams p = single_run();
    p.boundary = mode;
    auto es = make(p, 1);
    evaluate(es, sphere);
    EXPECT_LT(es.best()->fitness, -0.5);  // a random start is far from it
    const long long hit = evaluations_to_reach(es, sphere, -1e-10, 8000);
    EXPECT_GT(hit, 0) << "best " << es.best()->fitness << " after " << es.evaluations();
    EXPECT_LE(hit, 8000);
    EXPECT_EQ(es.restarts(), 0);
    EXPECT_LT(es.sigma(), 1e-4);
  }
}

TEST(Cmaes, IpopFindsTheGlobalMinimumOfALowDimensionalRastrigin) {
  // 10-D Rastrigin has about 10^10 local minima in the box. A single CMA-ES
  // with the default population gets stuck in one; IPOP's doubling
  // populations reach the global one (-1e-8) within 300,000 evaluations for
  // seeds 1-3 (measured 139,920, 137,210 and 253,920, after 6-7 restarts).
  const std::vector<GeneBound> box(10, GeneBound{-5.12, 5.12});
  for (std::uint64_t seed : {1, 2, 3}) {
    CmaesParams p;
    p.max_generations = 100000;
    auto single = make(single_run(), seed, box);
    EXPECT_EQ(evaluations_to_reach(single, shifted_rastrigin, -1e-8, 300000), -1) << "seed " << seed;
    EXPECT_TRUE(single.done());
    EXPECT_LT(single.best()->fitness, -0.5) << "seed " << seed;
    auto ipop = make(p, seed, box);
    const long long hit = evaluations_to_reach(ipop, shifted_rastrigin, -1e-8, 300000);
    EXPECT_GT(hit, 0) << "seed " << seed << ": best " << ipop.best()->fitness;
    EXPECT_GE(ipop.restarts(), 2) << "seed " << seed;
  }
}

TEST(Cmaes, IpopFindsTheGlobalMinimumOfThe61GeneRastrigin) {
  // The synthetic rastrigin objective (61 genes, optimum 0): restarts with
  // populations 16 .. 256 end at -7.96 (a local minimum) after 273,744
  // evaluations; the restart with population 512 reaches the global
  // minimum (-1e-9) after 564,269 (of a 650,000 budget).
  CmaesParams p;
  p.max_generations = 100000;
  auto es = make(p, 1);
  const long long hit = evaluations_to_reach(es, rastrigin61, -1e-9, 650000);
  EXPECT_GT(hit, 273744) << "best " << es.best()->fitness;  // not before the local minimum above
  EXPECT_LE(hit, 650000);
  EXPECT_EQ(es.restarts(), 5);
  EXPECT_EQ(es.ask().size(), 512u);
}

TEST(Cmaes, SameSeedSameRunDifferentSeedDifferentRun) {
  auto a = make(single_run(), 42), b = make(single_run(), 42), c = make(single_run(), 43);
  run_generations(a, 30, sphere);
  run_generations(b, 30, sphere);
  run_generations(c, 30, sphere);
  EXPECT_EQ(a.best()->fitness, b.best()->fitness);
  EXPECT_EQ(a.best()->genes, b.best()->genes);
  EXPECT_EQ(a.save_state(), b.save_state());
  EXPECT_NE(a.best()->fitness, c.best()->fitness);
  EXPECT_NE(a.ask()[0].genes, c.ask()[0].genes);
}

TEST(Cmaes, TellOrderDoesNotMatter) {
  auto forward = make(single_run(), 7), backward = make(single_run(), 7), shuffled = make(single_run(), 7);
  for (int g = 0; g < 8; ++g) {
    const auto orders = tell_orders(forward.pending().size(), static_cast<std::uint64_t>(100 + g));
    evaluate(forward, sphere);
    evaluate(backward, sphere, orders.reversed);
    evaluate(shuffled, sphere, orders.shuffled);
    ASSERT_EQ(forward.save_state(), backward.save_state()) << "generation " << g << " before advance";
    ASSERT_TRUE(forward.advance().ok());
    ASSERT_TRUE(backward.advance().ok());
    ASSERT_TRUE(shuffled.advance().ok());
    ASSERT_EQ(forward.ask()[3].genes, shuffled.ask()[3].genes) << "generation " << g;
    ASSERT_EQ(forward.save_state(), backward.save_state()) << "generation " << g;
    ASSERT_EQ(forward.save_state(), shuffled.save_state()) << "generation " << g;
  }
}

TEST(Cmaes, TiedFitnessGivesTheSameBestWhateverTheOrder) {
  auto a = make(single_run(), 8), b = make(single_run(), 8);
  expect_a_tie_keeps_the_first(a, b, 16);
  // A later generation's equal fitness does not replace the earlier best.
  ASSERT_TRUE(a.advance().ok());
  for (int i : a.pending()) ASSERT_TRUE(a.tell(i, 1.0).ok());
  EXPECT_EQ(a.best()->generation, 0);
  ASSERT_TRUE(a.tell(0, 1.0).ok());  // duplicate, harmless
  EXPECT_EQ(a.summary()->best_fitness, 1.0);
  EXPECT_EQ(a.summary()->mean_fitness, 1.0);
}

TEST(Cmaes, SaveRestoreAtEveryPointOfAGenerationContinuesBitIdentically) {
  // Saved after 0, 1, ..., 16 tells of generation 3 (complete included),
  // restored into a fresh object through Optimizer::restore, and run 12 more
  // generations: the same bytes as a run never interrupted.
  auto reference = make(single_run(), 9);
  run_generations(reference, 3, sphere);
  auto after = reference;
  run_generations(after, 13, sphere);
  const auto expected = after.save_state();
  const auto todo = reference.pending();
  ASSERT_EQ(todo.size(), 16u);
  for (std::size_t told = 0; told <= todo.size(); ++told) {
    auto interrupted = reference;
    for (std::size_t k = 0; k < told; ++k)
      ASSERT_TRUE(interrupted.tell(todo[k], sphere(interrupted.ask()[static_cast<std::size_t>(todo[k])].genes)).ok());
    const auto bytes = interrupted.save_state();
    auto restored = Optimizer::restore(bytes);
    ASSERT_TRUE(restored.ok()) << to_string(restored.errors());
    std::unique_ptr<Optimizer> resumed = std::move(restored).value();
    EXPECT_EQ(resumed->kind(), "cmaes");
    EXPECT_EQ(resumed->save_state(), bytes) << told;
    EXPECT_EQ(resumed->pending().size(), todo.size() - told);
    run_generations(*resumed, 13, sphere);
    ASSERT_EQ(resumed->save_state(), expected) << "saved after " << told << " tells";
    EXPECT_EQ(resumed->best()->genes, after.best()->genes);
    EXPECT_EQ(resumed->evaluations(), after.evaluations());
  }
}

TEST(Cmaes, SaveRestoreAcrossARestartContinuesBitIdentically) {
  // Two genes, flat fitness: tol_fun restarts the search; save in the middle
  // of the first generation after the restart and at the last one before it.
  auto reference = make_two_genes(200, 3, 10);
  std::vector<std::vector<std::uint8_t>> saves;
  for (int g = 0; g < 25; ++g) {
    const auto todo = reference.pending();
    for (std::size_t k = 0; k < todo.size(); ++k) {
      if (k == todo.size() / 2) saves.push_back(reference.save_state());
      ASSERT_TRUE(reference.tell(todo[k], 1.0).ok());
    }
    ASSERT_TRUE(reference.advance().ok());
  }
  ASSERT_EQ(reference.restarts(), 1);
  run_generations(reference, 10, flat);
  for (std::size_t s = 18; s < saves.size(); ++s) {  // generations 18 .. 24 (restart at 20)
    auto restored = Cmaes::restore(saves[s]);
    ASSERT_TRUE(restored.ok()) << to_string(restored.errors());
    Cmaes resumed = std::move(restored).value();
    run_generations(resumed, static_cast<int>(25 - s), flat);
    run_generations(resumed, 10, flat);
    ASSERT_EQ(resumed.save_state(), reference.save_state()) << "saved in generation " << s;
  }
}

TEST(Cmaes, ARestartDoublesThePopulationAndStartsAFreshDistribution) {
  // Two genes: population 6, tol_fun window 10 + ceil(60 / lambda). A flat
  // fitness spans 0, so the criterion holds as soon as the window is full:
  // after generation 19 (population 6), 34 (12) and 47 (24).
  auto es = make_two_genes(1000, 2, 11);
  std::vector<std::size_t> sizes;
  Eigen::VectorXd mean_before;
  while (!es.done()) {
    evaluate(es, flat);
    sizes.push_back(es.ask().size());
    if (es.done()) break;
    mean_before = es.mean();
    ASSERT_TRUE(es.advance().ok());
    if (es.generation() == 20 || es.generation() == 35) {
      EXPECT_EQ(es.sigma(), 0.3) << es.generation();
      EXPECT_EQ(es.covariance(), Eigen::MatrixXd::Identity(2, 2));
      EXPECT_NE(es.mean(), mean_before);
    }
  }
  ASSERT_EQ(sizes.size(), 48u);
  EXPECT_EQ(std::count(sizes.begin(), sizes.end(), 6u), 20);
  EXPECT_EQ(std::count(sizes.begin(), sizes.end(), 12u), 15);
  EXPECT_EQ(std::count(sizes.begin(), sizes.end(), 24u), 13);
  EXPECT_EQ(es.restarts(), 2);
  EXPECT_EQ(es.generation(), 47);
  EXPECT_EQ(es.evaluations(), 20 * 6 + 15 * 12 + 13 * 24);
  auto adv = es.advance();
  ASSERT_FALSE(adv.ok());
  EXPECT_EQ(adv.errors()[0].str(), "cmaes: generation 47: the run is done");
}

TEST(Cmaes, MaxGenerationsCountsOverAllRestarts) {
  auto es = make_two_genes(30, CmaesParams{}.max_restarts, 12);
  run_generations(es, 100, flat);
  EXPECT_TRUE(es.done());
  EXPECT_EQ(es.generation(), 29);
  EXPECT_EQ(es.restarts(), 1);  // the first restart began at generation 20
  EXPECT_EQ(es.evaluations(), 20 * 6 + 10 * 12);
}

TEST(Cmaes, AnInitialGenomeIsTheFirstMeanAndIndividualZero) {
  const auto start = objective("sphere").optimum_genes();
  auto es = Cmaes::create(single_run(), synthetic_genome_bounds(), 14, {start});
  ASSERT_TRUE(es.ok()) << to_string(es.errors());
  EXPECT_EQ(es->ask()[0].genes, start);
  const auto bounds = synthetic_genome_bounds();
  for (std::size_t i = 0; i < 61; ++i)
    EXPECT_EQ(es->mean()[static_cast<Eigen::Index>(i)], (start[i] - bounds[i].lo) / bounds[i].range());
  evaluate(es.value(), sphere);
  EXPECT_EQ(es->best()->index, 0);
  EXPECT_EQ(es->best()->fitness, sphere(start));
  EXPECT_GT(es->best()->fitness, -1e-30);
  expect_bad_initial_genomes_refused("cmaes", [](const auto& initial) {
    return Cmaes::create(single_run(), synthetic_genome_bounds(), 14, initial);
  });
}

TEST(Cmaes, BadParamsAndBoundsAreRejected) {
  expect_bad_bounds_refused("cmaes", [](const auto& bounds) { return Cmaes::create(single_run(), bounds, 1); });
  CmaesParams p;
  p.max_restarts = 17;  // 16 x 2^17 individuals in the last restart
  auto es = Cmaes::create(p, synthetic_genome_bounds(), 1);
  ASSERT_FALSE(es.ok());
  EXPECT_EQ(es.errors()[0].str(),
            "cmaes params: attribute 'max_restarts': the last restart's population 16 x 2^17 exceeds 1048576");
}

TEST(Cmaes, NonFiniteFitnessDuplicatesAndBadIndicesAreHandled) {
  auto es = make(single_run(), 11);
  auto r = es.tell(3, std::numeric_limits<double>::quiet_NaN());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors()[0].str(),
            "cmaes: generation 0 individual 3: fitness nan is not finite; score a failed evaluation with a finite "
            "penalty");
  ASSERT_EQ(es.ask().size(), 16u);
  expect_duplicates_and_bad_indices_handled(es, "cmaes");
}

// Byte offsets in the saved layout (cmaes.cpp), for n genes.
struct Layout {
  std::size_t n, params;
  std::size_t spare_flag() const { return 8 + 4 + 5 + 4 + 4 + params + 8 + 4 + 16 * n + 32; }
  std::size_t counters() const { return spare_flag() + 1 + 8; }
  std::size_t sigma() const { return counters() + 16; }
  std::size_t mean() const { return sigma() + 8; }
  std::size_t cov() const { return mean() + 24 * n; }
  std::size_t recent() const { return cov() + 16 * n * n + 8 * n; }
};

void put_f64(std::vector<std::uint8_t>& b, std::size_t at, double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  for (int i = 0; i < 8; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(bits >> (8 * i));
}

TEST(Cmaes, RngSpareNormalIsPartOfTheState) {
  // 3 genes x 7 individuals = 21 normals per generation: the Rng holds a
  // cached deviate after every other generation.
  CmaesParams p = single_run();
  p.population_size = 7;
  const std::vector<GeneBound> box(3, GeneBound{0.0, 1.0});
  auto es = make(p, 10, box);
  const Layout at{3, p.to_text().size()};
  auto bytes = es.save_state();
  if (bytes[at.spare_flag()] == 0) {
    run_generations(es, 1, flat);
    bytes = es.save_state();
  }
  ASSERT_EQ(bytes[at.spare_flag()], 1);
  auto kept = Cmaes::restore(bytes);
  auto lost_bytes = bytes;
  lost_bytes[at.spare_flag()] = 0;
  auto lost = Cmaes::restore(lost_bytes);
  ASSERT_TRUE(kept.ok() && lost.ok());
  auto f = [](const std::vector<double>& g) { return -g[0] * g[0] - g[1] - g[2]; };
  for (Optimizer* o : std::initializer_list<Optimizer*>{&es, &kept.value(), &lost.value()})
    for (int g = 0; g < 3; ++g) {
      for (int i : o->pending()) ASSERT_TRUE(o->tell(i, f(o->ask()[static_cast<std::size_t>(i)].genes)).ok());
      ASSERT_TRUE(o->advance().ok());
    }
  EXPECT_EQ(es.save_state(), kept.value().save_state());
  EXPECT_NE(es.save_state(), lost.value().save_state());
}

TEST(Cmaes, CorruptStateIsDiagnosedNotTrusted) {
  CmaesParams p = single_run();
  p.population_size = 4;
  const std::vector<GeneBound> box(3, GeneBound{0.0, 1.0});
  auto es = make(p, 15, box);
  run_generations(es, 2, flat);
  evaluate(es, flat);
  const auto bytes = es.save_state();
  ASSERT_TRUE(Cmaes::restore(bytes).ok());
  // Every truncation fails cleanly, naming a byte offset.
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    auto r = Cmaes::restore(std::span(bytes.data(), n));
    ASSERT_FALSE(r.ok()) << n;
    EXPECT_TRUE(r.errors()[0].file == "cmaes state" || r.errors()[0].file == "cmaes state params") << n;
    ASSERT_FALSE(Optimizer::restore(std::span(bytes.data(), n)).ok()) << n;
  }
  EXPECT_EQ(Cmaes::restore(std::span(bytes.data(), bytes.size() - 1)).errors()[0].str(),
            "cmaes state: byte " + std::to_string(bytes.size() - 8) + ": truncated at the evaluation count");
  auto extra = bytes;
  extra.push_back(0);
  EXPECT_EQ(Cmaes::restore(extra).errors()[0].message, "1 unexpected bytes after the state");

  const Layout at{3, p.to_text().size()};
  struct Case {
    std::size_t offset;
    double value;
    std::string message;
  };
  for (const Case& c : std::initializer_list<Case>{
           {at.sigma(), -0.5, "sigma -0.5 is not finite and > 0"},
           {at.sigma(), std::numeric_limits<double>::infinity(), "sigma inf is not finite and > 0"},
           {at.mean() + 8, 1.5, "mean of gene 1 is outside [0, 1]"},
           {at.mean() + 24 + 16, std::numeric_limits<double>::quiet_NaN(), "an evolution path is not finite"},
           {at.cov() + 8, 0.25, "the covariance matrix is not symmetric"},
           {at.cov(), std::numeric_limits<double>::quiet_NaN(), "the covariance matrix is not finite"},
           {at.cov(), -1.0, "covariance matrix diagonal 0 is not > 0"},
           {at.cov() + 72, 2.0, "the eigenvector matrix is not orthonormal"},
           {at.cov() + 144, 0.0, "axis length 0 is not finite and > 0"},
       }) {
    auto bad = bytes;
    put_f64(bad, c.offset, c.value);
    auto r = Optimizer::restore(bad);
    ASSERT_FALSE(r.ok()) << c.message;
    EXPECT_EQ(r.errors()[0].message, c.message);
    EXPECT_EQ(r.errors()[0].file, "cmaes state");
    EXPECT_EQ(r.errors()[0].element.rfind("byte ", 0), 0u) << r.errors()[0].element;
  }
  auto not_definite = bytes;  // symmetric, positive diagonal, but |C_01| > sqrt(C_00 C_11)
  put_f64(not_definite, at.cov() + 8, 1e3);
  put_f64(not_definite, at.cov() + 24, 1e3);
  EXPECT_EQ(Cmaes::restore(not_definite).errors()[0].message, "the covariance matrix is not positive definite");
  // Counters: generation past max, population not the restart's.
  auto past = bytes;
  past[at.counters()] = 0xff;
  past[at.counters() + 1] = 0xff;
  past[at.counters() + 2] = 0xff;
  EXPECT_EQ(Cmaes::restore(past).errors()[0].str(),
            "cmaes state: byte " + std::to_string(at.counters() + 16) + ": generation 16777215 is past max_generations");
  auto restart = bytes;
  restart[at.counters() + 4] = 1;  // restart 1 with max_restarts 0
  EXPECT_EQ(Cmaes::restore(restart).errors()[0].message, "restart 1 is past max_restarts");
  auto pop = bytes;
  const std::size_t recent_count = at.recent();
  const std::size_t pop_at = recent_count + 4 + 8 * bytes[recent_count];
  pop[pop_at] = 5;
  EXPECT_EQ(Cmaes::restore(pop).errors()[0].message, "population has 5 individuals, restart 0 has 4");
  auto wrong_tag = bytes;
  wrong_tag[12] = 'x';
  auto o = Optimizer::restore(wrong_tag);
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.errors()[0].str(), "optimiser state: unknown optimiser type 'xmaes'");
  // A GA state is not a CMA-ES state.
  EXPECT_EQ(Cmaes::restore(wrong_tag).errors()[0].message, "optimiser type is 'xmaes', expected 'cmaes'");
}

}  // namespace
}  // namespace strider::opt
