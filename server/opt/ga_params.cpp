#include "server/opt/ga_params.hpp"

#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <set>

namespace strider::opt {
namespace {

std::string format_double(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest exact round trip
  return std::string(buf, r.ptr);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool parse_int(std::string_view s, int& out) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_double(std::string_view s, double& out) {
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

}  // namespace

std::string_view to_string(CrossoverKind kind) { return kind == CrossoverKind::uniform ? "uniform" : "blend"; }
std::string_view to_string(BoundaryMode mode) { return mode == BoundaryMode::reflect ? "reflect" : "clamp"; }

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
    if (!(v >= 0.0 && v <= 1.0)) bad(key, "must be in [0, 1], got " + format_double(v));
  };
  unit("crossover_probability", crossover_probability);
  unit("mutation_probability", mutation_probability);
  if (!(blend_alpha >= 0.0 && std::isfinite(blend_alpha)))
    bad("blend_alpha", "must be finite and >= 0, got " + format_double(blend_alpha));
  if (!(mutation_sigma_fraction > 0.0 && std::isfinite(mutation_sigma_fraction)))
    bad("mutation_sigma_fraction", "must be finite and > 0, got " + format_double(mutation_sigma_fraction));
  if (stall_generations < 0) bad("stall_generations", "must be >= 0, got " + std::to_string(stall_generations));
  if (!(stall_fraction >= 0.0 && std::isfinite(stall_fraction)))
    bad("stall_fraction", "must be finite and >= 0, got " + format_double(stall_fraction));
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
  line("crossover_probability", format_double(crossover_probability));
  line("blend_alpha", format_double(blend_alpha));
  line("mutation_probability", format_double(mutation_probability));
  line("mutation_sigma_fraction", format_double(mutation_sigma_fraction));
  line("boundary", std::string(to_string(boundary)));
  line("stall_generations", std::to_string(stall_generations));
  line("stall_fraction", format_double(stall_fraction));
  return t;
}

Result<GaParams> GaParams::from_text(std::string_view text, std::string_view source) {
  GaParams p;
  Diagnostics d;
  using Setter = std::function<bool(std::string_view)>;
  auto int_key = [](int& field) { return Setter([&field](std::string_view v) { return parse_int(v, field); }); };
  auto dbl_key = [](double& field) { return Setter([&field](std::string_view v) { return parse_double(v, field); }); };
  const std::map<std::string_view, Setter> keys = {
      {"population_size", int_key(p.population_size)},
      {"max_generations", int_key(p.max_generations)},
      {"elite_count", int_key(p.elite_count)},
      {"tournament_size", int_key(p.tournament_size)},
      {"crossover",
       [&p](std::string_view v) {
         if (v == "uniform") p.crossover = CrossoverKind::uniform;
         else if (v == "blend") p.crossover = CrossoverKind::blend;
         else return false;
         return true;
       }},
      {"crossover_probability", dbl_key(p.crossover_probability)},
      {"blend_alpha", dbl_key(p.blend_alpha)},
      {"mutation_probability", dbl_key(p.mutation_probability)},
      {"mutation_sigma_fraction", dbl_key(p.mutation_sigma_fraction)},
      {"boundary",
       [&p](std::string_view v) {
         if (v == "reflect") p.boundary = BoundaryMode::reflect;
         else if (v == "clamp") p.boundary = BoundaryMode::clamp;
         else return false;
         return true;
       }},
      {"stall_generations", int_key(p.stall_generations)},
      {"stall_fraction", dbl_key(p.stall_fraction)},
  };
  std::set<std::string_view> seen;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) {
      d.push_back({std::string(source), line_no, "", "", "expected 'key = value', got '" + std::string(line) + "'"});
      continue;
    }
    const std::string_view key = trim(line.substr(0, eq));
    const std::string_view value = trim(line.substr(eq + 1));
    auto it = keys.find(key);
    if (it == keys.end()) {
      d.push_back({std::string(source), line_no, "", std::string(key), "unknown key"});
      continue;
    }
    if (!seen.insert(it->first).second) {
      d.push_back({std::string(source), line_no, "", std::string(key), "given twice"});
      continue;
    }
    if (!it->second(value))
      d.push_back({std::string(source), line_no, "", std::string(key), "invalid value '" + std::string(value) + "'"});
  }
  if (!d.empty()) return d;
  if (Diagnostics v = p.validate(source); !v.empty()) return v;
  return p;
}

}  // namespace strider::opt
