#include "server/opt/ga_operators.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace strider::opt {

double apply_boundary(double x, GeneBound b, BoundaryMode mode) {
  if (x >= b.lo && x <= b.hi) return x;
  if (mode == BoundaryMode::clamp) return std::clamp(x, b.lo, b.hi);
  const double w = b.range();
  double t = std::fmod(x - b.lo, 2.0 * w);
  if (t < 0.0) t += 2.0 * w;
  if (t > w) t = 2.0 * w - t;
  // Rounding in fmod can leave t a hair outside [0, w].
  return std::clamp(b.lo + t, b.lo, b.hi);
}

std::size_t tournament_select(std::span<const double> fitness, int size, Rng& rng) {
  assert(size >= 1 && !fitness.empty());
  std::size_t best = static_cast<std::size_t>(rng.below(fitness.size()));
  for (int i = 1; i < size; ++i) {
    const auto c = static_cast<std::size_t>(rng.below(fitness.size()));
    if (fitness[c] > fitness[best] || (fitness[c] == fitness[best] && c < best)) best = c;
  }
  return best;
}

void uniform_crossover(std::span<double> a, std::span<double> b, Rng& rng) {
  assert(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    if (rng.next_u64() >> 63) std::swap(a[i], b[i]);
}

void blend_crossover(std::span<double> a, std::span<double> b, double alpha, std::span<const GeneBound> bounds,
                     BoundaryMode mode, Rng& rng) {
  assert(a.size() == b.size() && a.size() == bounds.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double lo = std::min(a[i], b[i]);
    const double hi = std::max(a[i], b[i]);
    const double d = hi - lo;
    const double x = rng.uniform(lo - alpha * d, hi + alpha * d);
    const double y = rng.uniform(lo - alpha * d, hi + alpha * d);
    a[i] = apply_boundary(x, bounds[i], mode);
    b[i] = apply_boundary(y, bounds[i], mode);
  }
}

int gaussian_mutate(std::span<double> genes, std::span<const GeneBound> bounds, double probability,
                    double sigma_fraction, BoundaryMode mode, Rng& rng) {
  assert(genes.size() == bounds.size());
  int changed = 0;
  for (std::size_t i = 0; i < genes.size(); ++i) {
    if (rng.uniform01() >= probability) continue;
    const double step = rng.normal() * sigma_fraction * bounds[i].range();
    genes[i] = apply_boundary(genes[i] + step, bounds[i], mode);
    ++changed;
  }
  return changed;
}

}  // namespace strider::opt
