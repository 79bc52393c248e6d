#pragma once
// GA operators as free functions so each can be tested on its own. All draw
// from the caller's Rng; none looks at anything but its arguments, so the
// sequence of draws (and the result) depends only on the Rng state and the
// inputs.
#include <cstddef>
#include <span>

#include "common/core/rng.hpp"
#include "server/opt/ga_params.hpp"
#include "common/objective/gene_bound.hpp"

namespace strider::opt {

// Maps x back into [b.lo, b.hi]: clamp pins it to the nearer bound; reflect
// folds it back like a mirror (repeatedly if it is more than a range away).
// Precondition: x finite.
double apply_boundary(double x, GeneBound b, BoundaryMode mode);

// Winner of a tournament of `size` contestants drawn with replacement from
// [0, fitness.size()); higher fitness wins, ties go to the lower index (so
// the result never depends on how equal fitness values arrived).
// Preconditions: size >= 1, fitness non-empty.
std::size_t tournament_select(std::span<const double> fitness, int size, Rng& rng);

// Swaps each gene between a and b with probability 1/2. a.size() == b.size().
void uniform_crossover(std::span<double> a, std::span<double> b, Rng& rng);

// BLX-alpha: each child gene uniform in [min - alpha d, max + alpha d] with
// d = |a_i - b_i|, then mapped into bounds.
void blend_crossover(std::span<double> a, std::span<double> b, double alpha, std::span<const GeneBound> bounds,
                     BoundaryMode mode, Rng& rng);

// Each gene, with probability `probability`, gets N(0, (sigma_fraction *
// range)^2) added and is mapped into bounds. Returns how many genes changed.
int gaussian_mutate(std::span<double> genes, std::span<const GeneBound> bounds, double probability,
                    double sigma_fraction, BoundaryMode mode, Rng& rng);

}  // namespace strider::opt
