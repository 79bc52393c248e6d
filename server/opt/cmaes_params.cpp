#include "server/opt/cmaes_params.hpp"

#include <cmath>
#include <map>

#include "common/core/exact_number.hpp"
#include "server/opt/params_text.hpp"

namespace strider::opt {

int CmaesParams::initial_population(int genes) const {
  if (population_size > 0) return population_size;
  return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(genes))));
}

int CmaesParams::population_of_restart(int genes, int restart) const {
  return initial_population(genes) << restart;
}

Diagnostics CmaesParams::validate(std::string_view source) const {
  Diagnostics d;
  auto bad = [&](const char* key, std::string message) {
    d.push_back(Diagnostic{std::string(source), 0, "", key, std::move(message)});
  };
  if (population_size != 0 && (population_size < 2 || population_size > kCmaesMaxPopulation))
    bad("population_size", "must be 0 (default) or in [2, " + std::to_string(kCmaesMaxPopulation) + "], got " +
                               std::to_string(population_size));
  if (max_generations < 1) bad("max_generations", "must be at least 1, got " + std::to_string(max_generations));
  if (!(sigma0_fraction > 0.0 && std::isfinite(sigma0_fraction)))
    bad("sigma0_fraction", "must be finite and > 0, got " + exact_number(sigma0_fraction));
  if (max_restarts < 0 || max_restarts > 20) {
    bad("max_restarts", "must be in [0, 20], got " + std::to_string(max_restarts));
  } else if (population_size >= 2 && population_size <= kCmaesMaxPopulation &&
             (static_cast<long long>(population_size) << max_restarts) > kCmaesMaxPopulation) {
    bad("max_restarts", "the last restart's population " + std::to_string(population_size) + " x 2^" +
                            std::to_string(max_restarts) + " exceeds " + std::to_string(kCmaesMaxPopulation));
  }
  auto positive = [&](const char* key, double v) {
    if (!(v > 0.0 && std::isfinite(v))) bad(key, "must be finite and > 0, got " + exact_number(v));
  };
  positive("tol_fun", tol_fun);
  positive("tol_x", tol_x);
  if (!(max_condition > 1.0 && std::isfinite(max_condition)))
    bad("max_condition", "must be finite and > 1, got " + exact_number(max_condition));
  return d;
}

std::string CmaesParams::to_text() const {
  std::string t;
  auto line = [&](const char* key, const std::string& value) { t += std::string(key) + " = " + value + "\n"; };
  line("population_size", std::to_string(population_size));
  line("max_generations", std::to_string(max_generations));
  line("sigma0_fraction", exact_number(sigma0_fraction));
  line("max_restarts", std::to_string(max_restarts));
  line("tol_fun", exact_number(tol_fun));
  line("tol_x", exact_number(tol_x));
  line("max_condition", exact_number(max_condition));
  line("boundary", std::string(to_string(boundary)));
  return t;
}

Result<CmaesParams> CmaesParams::from_text(std::string_view text, std::string_view source) {
  CmaesParams p;
  const std::map<std::string_view, ParamSetter> keys = {
      {"population_size", int_param(p.population_size)},
      {"max_generations", int_param(p.max_generations)},
      {"sigma0_fraction", double_param(p.sigma0_fraction)},
      {"max_restarts", int_param(p.max_restarts)},
      {"tol_fun", double_param(p.tol_fun)},
      {"tol_x", double_param(p.tol_x)},
      {"max_condition", double_param(p.max_condition)},
      {"boundary", boundary_param(p.boundary)},
  };
  const Diagnostics d = parse_params_text(text, source, keys);
  if (!d.empty()) return d;
  if (Diagnostics v = p.validate(source); !v.empty()) return v;
  return p;
}

}  // namespace strider::opt
