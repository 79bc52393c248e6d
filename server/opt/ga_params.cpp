#include "server/opt/ga_params.hpp"

#include <cmath>
#include <map>

#include "common/core/exact_number.hpp"
#include "server/opt/params_text.hpp"

namespace strider::opt {
std::string_view to_string(CrossoverKind kind) { return kind == CrossoverKind::uniform ? "uniform" : "blend"; }
std::string_view to_string(BoundaryMode mode) { return mode == BoundaryMode::reflect ? "reflect" : "clamp"; }

std::function<bool(std::string_view)> boundary_param(BoundaryMode& field) {
  return [&field](std::string_view v) {
    if (v == "reflect") field = BoundaryMode::reflect;
    else if (v == "clamp") field = BoundaryMode::clamp;
    else return false;
    return true;
  };
}

Diagnostics GaParams::validate(std::string_view source) const {
  Diagnostics d;
  auto bad = [&](const char* key, std::string message) {
    d.push_back(Diagnostic{std::string(source), 0, "", key, std::move(message)});
  };
  if (population_size < 2) bad("population_size", "must be at least 2, got " + std::to_string(population_size));
  if (max_generations < 1) bad("max_generations", "must be at least 1, got " + std::to_string(max_generations));
  if (elite_count < 0 || elite_count >= population_size)
    bad("elite_count", "must be in [0, population_size), got " + std::to_string(elite_count));
  if (tournament_size < 1) bad("tournament_size", "must be at least 1, got " + std::to_string(tournament_size));
  auto unit = [&](const char* key, double v) {
    if (!(v >= 0.0 && v <= 1.0)) bad(key, "must be in [0, 1], got " + exact_number(v));
  };
  unit("crossover_probability", crossover_probability);
  unit("mutation_probability", mutation_probability);
  if (!(blend_alpha >= 0.0 && std::isfinite(blend_alpha)))
    bad("blend_alpha", "must be finite and >= 0, got " + exact_number(blend_alpha));
  if (!(mutation_sigma_fraction > 0.0 && std::isfinite(mutation_sigma_fraction)))
    bad("mutation_sigma_fraction", "must be finite and > 0, got " + exact_number(mutation_sigma_fraction));
  if (stall_generations < 0) bad("stall_generations", "must be >= 0, got " + std::to_string(stall_generations));
  if (!(stall_fraction >= 0.0 && std::isfinite(stall_fraction)))
    bad("stall_fraction", "must be finite and >= 0, got " + exact_number(stall_fraction));
  return d;
}

std::string GaParams::to_text() const {
  std::string t;
  auto line = [&](const char* key, const std::string& value) { t += std::string(key) + " = " + value + "\n"; };
  line("population_size", std::to_string(population_size));
  line("max_generations", std::to_string(max_generations));
  line("elite_count", std::to_string(elite_count));
  line("tournament_size", std::to_string(tournament_size));
  line("crossover", std::string(to_string(crossover)));
  line("crossover_probability", exact_number(crossover_probability));
  line("blend_alpha", exact_number(blend_alpha));
  line("mutation_probability", exact_number(mutation_probability));
  line("mutation_sigma_fraction", exact_number(mutation_sigma_fraction));
  line("boundary", std::string(to_string(boundary)));
  line("stall_generations", std::to_string(stall_generations));
  line("stall_fraction", exact_number(stall_fraction));
  return t;
}

Result<GaParams> GaParams::from_text(std::string_view text, std::string_view source) {
  GaParams p;
  const std::map<std::string_view, ParamSetter> keys = {
      {"population_size", int_param(p.population_size)},
      {"max_generations", int_param(p.max_generations)},
      {"elite_count", int_param(p.elite_count)},
      {"tournament_size", int_param(p.tournament_size)},
      {"crossover",
       [&p](std::string_view v) {
         if (v == "uniform") p.crossover = CrossoverKind::uniform;
         else if (v == "blend") p.crossover = CrossoverKind::blend;
         else return false;
         return true;
       }},
      {"crossover_probability", double_param(p.crossover_probability)},
      {"blend_alpha", double_param(p.blend_alpha)},
      {"mutation_probability", double_param(p.mutation_probability)},
      {"mutation_sigma_fraction", double_param(p.mutation_sigma_fraction)},
      {"boundary", boundary_param(p.boundary)},
      {"stall_generations", int_param(p.stall_generations)},
      {"stall_fraction", double_param(p.stall_fraction)},
  };
  const Diagnostics d = parse_params_text(text, source, keys);
  if (!d.empty()) return d;
  if (Diagnostics v = p.validate(source); !v.empty()) return v;
  return p;
}

}  // namespace strider::opt
