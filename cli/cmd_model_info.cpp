// strider model-info: what a model file compiles to (hash, masses, muscles,
// genome layout, provenance counts).
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/json_output.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/gait_quality.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage = "usage: strider model-info --model FILE [--json]\n";
constexpr CommandErrors kErrors{"model-info"};

int run(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--model"}, {"--json", "--help"}});
  if (auto stop = check_usage(a, kUsage, {"--model"}, kErrors)) return *stop;
  const auto loaded = load_model_file(*a.value("--model"));
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", to_string(loaded.errors()).c_str());
    return 1;
  }
  const CompiledModel& m = loaded.value();
  const genome::GenomeLayout layout(m);
  std::map<std::string, int> provenance;
  for (const auto& p : m.provenance) ++provenance[p.status];
  for (const char* s : {"SOURCED", "DERIVED", "PLACEHOLDER"}) provenance.emplace(s, 0);

  if (a.has("--json")) {
    Json j = Json::object();
    j["name"] = m.name;
    j["hash"] = m.content_hash;
    j["total_mass_kg"] = json_number(m.total_mass_kg);
    j["leg_length_m"] = json_number(m.leg_length_m);
    j["trunk_speed_m_s"] = json_number(m.trunk_speed_m_s);
    j["dt_s"] = json_number(m.world.dt_s);
    j["time_limit_s"] = json_number(m.world.time_limit_s);
    j["good_quality_distance_m"] = json_number(m.evaluation.good_quality_distance_m);
    Json segments = Json::array();
    for (const auto& s : m.segments) {
      Json e = Json::object();
      e["name"] = s.name;
      e["mass_kg"] = json_number(s.mass_kg);
      e["length_m"] = json_number(s.length_m);
      e["inertia_kg_m2"] = json_number(s.inertia_kg_m2);
      segments.push_back(std::move(e));
    }
    j["segments"] = std::move(segments);
    Json muscles = Json::array();
    for (const auto& mu : m.muscles) {
      Json e = Json::object();
      e["name"] = mu.name;
      e["fmax_n"] = json_number(mu.fmax_n);
      e["fibre_length_m"] = json_number(mu.fibre_length_m);
      e["tendon_length_m"] = json_number(mu.tendon_length_m);
      e["wrapped"] = mu.wrap.has_value();
      muscles.push_back(std::move(e));
    }
    j["muscles"] = std::move(muscles);
    j["genes"] = layout.gene_count();
    Json bounds = Json::array();
    for (const auto& b : layout.all_bounds()) bounds.push_back(Json::array({b.lo, b.hi}));
    j["gene_bounds"] = std::move(bounds);
    Json prov = Json::object();
    for (const auto& [status, count] : provenance) prov[status] = count;
    j["provenance"] = std::move(prov);
    std::printf("%s\n", json_text(j).c_str());
    return 0;
  }
  std::printf("model         %s\n", m.name.c_str());
  std::printf("hash          %s\n", m.content_hash.c_str());
  std::printf("total mass    %.4f kg\n", m.total_mass_kg);
  std::printf("leg length    %.4f m (start trunk speed %.4g m/s)\n", m.leg_length_m, m.trunk_speed_m_s);
  std::printf("world         dt %.3g s, time limit %.3g s\n", m.world.dt_s, m.world.time_limit_s);
  std::printf("good quality  %s within the time limit\n", sim::describe_good_quality(m).c_str());
  std::printf("segments      %zu\n", m.segments.size());
  for (const auto& s : m.segments)
    std::printf("  %-16s %9.4f kg %7.4f m\n", s.name.c_str(), s.mass_kg, s.length_m);
  std::printf("muscles       %zu\n", m.muscles.size());
  for (const auto& mu : m.muscles)
    std::printf("  %-20s Fmax %8.1f N  fibre %.4f m  tendon %.4f m%s\n", mu.name.c_str(), mu.fmax_n,
                mu.fibre_length_m, mu.tendon_length_m, mu.wrap ? "  (wrapped)" : "");
  std::printf("genes         %zu: cycle time %g-%g s, activations %g-%g\n", layout.gene_count(),
              m.genome.cycle_time_min_s, m.genome.cycle_time_max_s, m.genome.activation_min,
              m.genome.activation_max);
  std::printf("provenance    %d SOURCED, %d DERIVED, %d PLACEHOLDER\n", provenance["SOURCED"],
              provenance["DERIVED"], provenance["PLACEHOLDER"]);
  return 0;
}

const bool kRegistered =
    register_command({"model-info", "describe a model file (hash, masses, muscles, genes)", &run});

}  // namespace
}  // namespace strider::cli
