#pragma once
// Closed interval [lo, hi] a gene must stay in. The optimiser works in gene
// units; the genome layout (common/genome) decides what a gene means.
namespace strider::opt {

struct GeneBound {
  double lo = 0.0;  // inclusive
  double hi = 1.0;  // inclusive; precondition lo < hi, both finite
  double range() const { return hi - lo; }
};

}  // namespace strider::opt
