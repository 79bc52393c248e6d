#include "server/opt/de_params.hpp"

#include <cmath>
#include <map>

#include "common/core/exact_number.hpp"
#include "server/opt/params_text.hpp"

namespace strider::opt {

std::string_view to_string(DeStrategy strategy) { return strategy == DeStrategy::rand1 ? "rand1" : "pbest1"; }

Diagnostics DeParams::validate(std::string_view source) const {
  Diagnostics d;
  auto bad = [&](const char* key, std::string message) {
    d.push_back(Diagnostic{std::string(source), 0, "", key, std::move(message)});
  };
  if (population_size < 4 || population_size > kDeMaxPopulation)
    bad("population_size", "must be in [4, " + std::to_string(kDeMaxPopulation) + "] (a mutant needs three others), got " +
                               std::to_string(population_size));
  if (max_generations < 1) bad("max_generations", "must be at least 1, got " + std::to_string(max_generations));
  if (!(pbest_fraction > 0.0 && pbest_fraction <= 1.0))
    bad("pbest_fraction", "must be in (0, 1], got " + exact_number(pbest_fraction));
  if (stall_generations < 0) bad("stall_generations", "must be >= 0, got " + std::to_string(stall_generations));
  if (!(stall_fraction >= 0.0 && std::isfinite(stall_fraction)))
    bad("stall_fraction", "must be finite and >= 0, got " + exact_number(stall_fraction));
  return d;
}

std::string DeParams::to_text() const {
  std::string t;
  auto line = [&](const char* key, const std::string& value) { t += std::string(key) + " = " + value + "\n"; };
  line("population_size", std::to_string(population_size));
  line("max_generations", std::to_string(max_generations));
  line("strategy", std::string(to_string(strategy)));
  line("pbest_fraction", exact_number(pbest_fraction));
  line("stall_generations", std::to_string(stall_generations));
  line("stall_fraction", exact_number(stall_fraction));
  return t;
}

Result<DeParams> DeParams::from_text(std::string_view text, std::string_view source) {
  DeParams p;
  auto strategy = [&p](std::string_view v) {
    if (v == "rand1") p.strategy = DeStrategy::rand1;
    else if (v == "pbest1") p.strategy = DeStrategy::pbest1;
    else return false;
    return true;
  };
  const std::map<std::string_view, ParamSetter> keys = {
      {"population_size", int_param(p.population_size)},
      {"max_generations", int_param(p.max_generations)},
      {"strategy", strategy},
      {"pbest_fraction", double_param(p.pbest_fraction)},
      {"stall_generations", int_param(p.stall_generations)},
      {"stall_fraction", double_param(p.stall_fraction)},
  };
  const Diagnostics d = parse_params_text(text, source, keys);
  if (!d.empty()) return d;
  if (Diagnostics v = p.validate(source); !v.empty()) return v;
  return p;
}

}  // namespace strider::opt
