#pragma once
// Parameters of CMA-ES (server/opt/cmaes.hpp). Stored with every run in
// runs.ga_params (the column holds the parameters of whichever optimiser
// runs.optimiser_kind names) in the same text form as GaParams: one
// `key = value` per line, '#' comments, missing keys take the defaults
// below, doubles in their shortest exact form.
//
// CMA-ES works in normalised coordinates: each gene's [lo, hi] maps to
// [0, 1], so one step size fits genes of any unit (cycle time in seconds,
// activations in [0, 1]).
#include <string>
#include <string_view>

#include "common/core/diagnostic.hpp"
#include "common/core/result.hpp"
#include "server/opt/ga_params.hpp"  // BoundaryMode

namespace strider::opt {

// Largest generation CMA-ES may ever ask for (after every restart's
// doubling): individual indices must fit the server's 20-bit wire field.
inline constexpr int kCmaesMaxPopulation = 1 << 20;

struct CmaesParams {
  // Individuals of the first generation; 0 = the usual 4 + floor(3 ln n)
  // for n genes (16 for the 61-gene layout). Each restart doubles it.
  int population_size = 0;
  // Generations evaluated at most, counted over all restarts (0 .. max-1).
  int max_generations = 1000;
  // Initial step size in normalised coordinates (a fraction of each gene's
  // range), > 0; also the step size every restart begins with.
  double sigma0_fraction = 0.3;
  // IPOP: restarts after a stop criterion, each with twice the population
  // and a new mean drawn uniformly in the bounds. 0 = a single run.
  int max_restarts = 9;
  // Stop (and restart) criteria, as in Hansen's tutorial:
  // - tol_fun: the best fitness of the last 10 + ceil(30 n / lambda)
  //   generations and every fitness of the current one span less than this;
  double tol_fun = 1e-12;
  // - tol_x: sigma * max(|p_c,i|, sqrt(C_ii)) below this for every gene
  //   (normalised units, i.e. a fraction of the gene's range);
  double tol_x = 1e-11;
  // - max_condition: the covariance matrix's condition number exceeds this.
  double max_condition = 1e14;
  // How a sampled point outside [0, 1] is brought inside before it is sent
  // for evaluation: folded back (reflect) or put on the bound (clamp). The
  // point evaluated is the point that enters the update (cmaes.hpp).
  BoundaryMode boundary = BoundaryMode::reflect;

  // The population of the first generation for n genes (resolves 0).
  int initial_population(int genes) const;
  // The population of restart r (0 = the first run) for n genes.
  int population_of_restart(int genes, int restart) const;

  // Every violated constraint, each naming the key; empty when valid.
  Diagnostics validate(std::string_view source = "cmaes params") const;
  std::string to_text() const;
  // Parses and validates; diagnostics carry the line number.
  static Result<CmaesParams> from_text(std::string_view text, std::string_view source = "cmaes params");

  bool operator==(const CmaesParams&) const = default;
};

}  // namespace strider::opt
