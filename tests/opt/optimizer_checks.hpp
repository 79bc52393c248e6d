#pragma once
// What the GA and CMA-ES tests both do to an Optimizer: tell generations
// their fitness (in any order) and check the rules every optimiser keeps
// (bounds, ties, duplicates, bad indices, bad starts), so the two suites
// state each rule once.
#include <gtest/gtest.h>

#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include "common/core/rng.hpp"
#include "common/objective/synthetic_objective.hpp"
#include "server/opt/optimizer.hpp"

namespace strider::opt::testing {

using Fitness = std::function<double(const std::vector<double>&)>;

// Tells every pending individual, in the given order of positions.
inline void evaluate(Optimizer& opt, const Fitness& f, const std::vector<int>& order = {}) {
  std::vector<int> todo = opt.pending();
  if (!order.empty()) {
    std::vector<int> shuffled;
    for (int k : order)
      if (static_cast<std::size_t>(k) < todo.size()) shuffled.push_back(todo[static_cast<std::size_t>(k)]);
    todo = shuffled;
  }
  for (int i : todo) {
    auto r = opt.tell(i, f(opt.ask()[static_cast<std::size_t>(i)].genes));
    ASSERT_TRUE(r.ok()) << to_string(r.errors());
  }
}

inline void run_generations(Optimizer& opt, int n, const Fitness& f) {
  for (int g = 0; g < n; ++g) {
    evaluate(opt, f);
    if (opt.done()) return;
    ASSERT_TRUE(opt.advance().ok());
  }
}

// The same with a synthetic objective's fitness.
inline void evaluate(Optimizer& opt, const SyntheticObjective& f, const std::vector<int>& order = {}) {
  evaluate(opt, [&f](const std::vector<double>& g) { return f.fitness(g); }, order);
}
inline void run_generations(Optimizer& opt, int n, const SyntheticObjective& f) {
  run_generations(opt, n, [&f](const std::vector<double>& g) { return f.fitness(g); });
}

// Every individual has all its genes, within `bounds`, and no fitness yet.
inline void expect_unevaluated_within(const Optimizer& opt, const std::vector<GeneBound>& bounds) {
  for (const auto& c : opt.ask()) {
    ASSERT_EQ(c.genes.size(), bounds.size());
    EXPECT_FALSE(c.fitness);
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      EXPECT_GE(c.genes[i], bounds[i].lo);
      EXPECT_LE(c.genes[i], bounds[i].hi);
    }
  }
}

// Stops the test at the first gene outside `bounds`; counts into `on_bound`
// (if given) the genes that lie exactly on one.
inline void assert_within(const Optimizer& opt, const std::vector<GeneBound>& bounds, int* on_bound = nullptr) {
  for (const auto& c : opt.ask())
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      ASSERT_GE(c.genes[i], bounds[i].lo);
      ASSERT_LE(c.genes[i], bounds[i].hi);
      if (on_bound) *on_bound += c.genes[i] == bounds[i].lo || c.genes[i] == bounds[i].hi;
    }
}

// Positions 0 .. n-1 backwards, and shuffled by a generator seeded `seed`.
struct TellOrders {
  std::vector<int> reversed, shuffled;
};
inline TellOrders tell_orders(std::size_t n, std::uint64_t seed) {
  TellOrders o{std::vector<int>(n), std::vector<int>(n)};
  std::iota(o.reversed.rbegin(), o.reversed.rend(), 0);
  std::iota(o.shuffled.begin(), o.shuffled.end(), 0);
  Rng order_rng(seed);
  for (std::size_t i = o.shuffled.size(); i > 1; --i) std::swap(o.shuffled[i - 1], o.shuffled[order_rng.below(i)]);
  return o;
}

// Two optimisers made alike, told one fitness for all `n` individuals
// forwards and backwards: the first individual is the best in both, and
// their states agree.
inline void expect_a_tie_keeps_the_first(Optimizer& a, Optimizer& b, int n) {
  for (int i = 0; i < n; ++i) ASSERT_TRUE(a.tell(i, 1.0).ok());
  for (int i = n - 1; i >= 0; --i) ASSERT_TRUE(b.tell(i, 1.0).ok());
  EXPECT_EQ(a.best()->index, 0);
  EXPECT_EQ(b.best()->index, 0);
  EXPECT_EQ(a.save_state(), b.save_state());
}

// A fresh optimiser (its diagnostics prefixed `who`): the same fitness twice
// is a duplicate, another value or an index past the population an error,
// and a generation with fitness missing does not advance.
inline void expect_duplicates_and_bad_indices_handled(Optimizer& opt, const std::string& who) {
  const std::string population = std::to_string(opt.ask().size());
  EXPECT_EQ(opt.tell(5, 1.5).value(), TellOutcome::recorded);
  EXPECT_EQ(opt.tell(5, 1.5).value(), TellOutcome::duplicate);
  auto r = opt.tell(5, 2.0);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors()[0].str(), who + ": generation 0 individual 5: already has fitness 1.5; refusing a different value 2");
  r = opt.tell(static_cast<int>(opt.ask().size()), 1.0);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors()[0].str(),
            who + ": generation 0 individual " + population + ": index out of range (population " + population + ")");
  EXPECT_EQ(opt.evaluations(), 1);
  auto adv = opt.advance();
  ASSERT_FALSE(adv.ok());
  EXPECT_EQ(adv.errors()[0].str(),
            who + ": generation 0: " + std::to_string(opt.ask().size() - 1) + " individuals still have no fitness");
}

// `create(initial genomes)` refuses, with diagnostics prefixed `who`, a
// genome with a gene out of bounds and one of the wrong length.
template <class Create>
void expect_bad_initial_genomes_refused(const std::string& who, Create create) {
  auto wrong = create(std::vector<std::vector<double>>{std::vector<double>(61, 2.0), {1.0}});
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(to_string(wrong.errors()), who + ": initial genome 0: has a gene outside its bounds\n" + who +
                                           ": initial genome 1: has 1 genes, expected 61\n");
}

// `create(bounds)` refuses, with a diagnostic prefixed `who`, bounds that are
// not lo < hi.
template <class Create>
void expect_bad_bounds_refused(const std::string& who, Create create) {
  auto wrong = create(std::vector<GeneBound>{{0.0, 1.0}, {1.0, 1.0}});
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.errors()[0].str(), who + ": gene 1: bounds must be finite with lo < hi, got [1, 1]");
}

}  // namespace strider::opt::testing
