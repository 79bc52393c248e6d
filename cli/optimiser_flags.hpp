#pragma once
// The optimiser flags of `strider run create` and `strider campaign create`
// (--optimiser, --population, --generations and each optimiser's own), read
// into the parameters' text form that a run stores.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include "cli/args.hpp"
#include "common/core/result.hpp"
#include "server/opt/cmaes_params.hpp"
#include "server/opt/ga_params.hpp"

namespace strider::cli {

// Integer flag in [lo, hi]; writes an error and returns false otherwise.
inline bool int_flag(const ParsedArgs& a, const std::string& flag, long long lo, long long hi, int* out, std::string* error) {
  const auto v = a.value(flag);
  if (!v) return true;
  const auto n = parse_u64(*v);
  if (!n || static_cast<long long>(*n) < lo || static_cast<long long>(*n) > hi) {
    *error = flag + " '" + *v + "' is not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    return false;
  }
  *out = static_cast<int>(*n);
  return true;
}

inline bool double_flag(const ParsedArgs& a, const std::string& flag, double* out, std::string* error) {
  const auto v = a.value(flag);
  if (!v) return true;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(v->c_str(), &end);
  if (v->empty() || *end != '\0' || errno == ERANGE || !std::isfinite(d)) {
    *error = flag + " '" + *v + "' is not a number";
    return false;
  }
  *out = d;
  return true;
}

// The chosen optimiser's parameters, as text, from the flags over `base`
// (a stored parameters' text of the same optimiser; empty: the defaults). A
// flag error (a usage error) is written to *error and the text is left
// empty; invalid parameters are diagnostics.
inline Result<std::string> optimiser_params(const ParsedArgs& a, const std::string& kind, std::string* error,
                                            const std::string& base = "") {
  auto refuse = [&](std::initializer_list<const char*> flags) {
    for (const char* f : flags)
      if (a.has(f)) {
        *error = std::string(f) + " is not a parameter of --optimiser " + kind;
        return true;
      }
    return false;
  };
  if (kind == "cmaes") {
    if (refuse({"--elite", "--tournament", "--crossover", "--mutation-probability", "--mutation-sigma",
                "--stall-generations"}))
      return std::string();
    const Result<opt::CmaesParams> stored = opt::CmaesParams::from_text(base);
    if (!stored.ok()) return stored.errors();
    opt::CmaesParams params = stored.value();
    if (!int_flag(a, "--population", 2, opt::kCmaesMaxPopulation, &params.population_size, error) ||
        !int_flag(a, "--generations", 1, 100000000, &params.max_generations, error) ||
        !int_flag(a, "--restarts", 0, 20, &params.max_restarts, error) ||
        !double_flag(a, "--sigma0", &params.sigma0_fraction, error))
      return std::string();
    if (Diagnostics d = params.validate("CMA-ES parameters"); !d.empty()) return d;
    return params.to_text();
  }
  if (refuse({"--sigma0", "--restarts"})) return std::string();
  const Result<opt::GaParams> stored = opt::GaParams::from_text(base);
  if (!stored.ok()) return stored.errors();
  opt::GaParams params = stored.value();
  if (!int_flag(a, "--population", 2, 10000000, &params.population_size, error) ||
      !int_flag(a, "--generations", 1, 100000000, &params.max_generations, error) ||
      !int_flag(a, "--elite", 0, 10000000, &params.elite_count, error) ||
      !int_flag(a, "--tournament", 1, 10000000, &params.tournament_size, error) ||
      !int_flag(a, "--stall-generations", 0, 100000000, &params.stall_generations, error) ||
      !double_flag(a, "--mutation-probability", &params.mutation_probability, error) ||
      !double_flag(a, "--mutation-sigma", &params.mutation_sigma_fraction, error))
    return std::string();
  if (const auto c = a.value("--crossover")) {
    if (*c == "uniform") params.crossover = opt::CrossoverKind::uniform;
    else if (*c == "blend") params.crossover = opt::CrossoverKind::blend;
    else {
      *error = "--crossover '" + *c + "' is not uniform or blend";
      return std::string();
    }
  }
  if (Diagnostics d = params.validate("GA parameters"); !d.empty()) return d;
  return params.to_text();
}

}  // namespace strider::cli
