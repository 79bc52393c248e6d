// strider model-info: what a model file compiles to (hash, masses, muscles,
// genome layout, provenance counts).
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_registry.hpp"
#include "cli/json_writer.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage = "usage: strider model-info --model FILE [--json]\n";

int run(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--model"}, {"--json", "--help"}});
  if (a.has("--help")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (!a.error.empty() || !a.has("--model")) {
    std::fprintf(stderr, "strider model-info: %s\n%s",
                 a.error.empty() ? "--model is required" : a.error.c_str(), kUsage);
    return 2;
  }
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
    JsonWriter j;
    j.string("name", m.name);
    j.string("hash", m.content_hash);
    j.number("total_mass_kg", m.total_mass_kg);
    j.number("leg_length_m", m.leg_length_m);
    j.number("trunk_speed_m_s", m.trunk_speed_m_s);
    j.number("dt_s", m.world.dt_s);
    j.number("time_limit_s", m.world.time_limit_s);
    std::string segs = "[";
    for (const auto& s : m.segments) {
      JsonWriter e;
      e.string("name", s.name);
      e.number("mass_kg", s.mass_kg);
      e.number("length_m", s.length_m);
      e.number("inertia_kg_m2", s.inertia_kg_m2);
      segs += (segs.size() > 1 ? "," : "") + e.str();
    }
    j.raw("segments", segs + "]");
    std::string mus = "[";
    for (const auto& mu : m.muscles) {
      JsonWriter e;
      e.string("name", mu.name);
      e.number("fmax_n", mu.fmax_n);
      e.number("fibre_length_m", mu.fibre_length_m);
      e.number("tendon_length_m", mu.tendon_length_m);
      e.boolean("wrapped", mu.wrap.has_value());
      mus += (mus.size() > 1 ? "," : "") + e.str();
    }
    j.raw("muscles", mus + "]");
    j.integer("genes", static_cast<long long>(layout.gene_count()));
    std::string bounds = "[";
    for (const auto& b : layout.all_bounds())
      bounds += (bounds.size() > 1 ? ",[" : "[") + JsonWriter::format(b.lo) + "," +
                JsonWriter::format(b.hi) + "]";
    j.raw("gene_bounds", bounds + "]");
    JsonWriter prov;
    for (const auto& [status, count] : provenance) prov.integer(status, count);
    j.raw("provenance", prov.str());
    std::printf("%s\n", j.str().c_str());
    return 0;
  }
  std::printf("model         %s\n", m.name.c_str());
  std::printf("hash          %s\n", m.content_hash.c_str());
  std::printf("total mass    %.4f kg\n", m.total_mass_kg);
  std::printf("leg length    %.4f m (start trunk speed %.4g m/s)\n", m.leg_length_m, m.trunk_speed_m_s);
  std::printf("world         dt %.3g s, time limit %.3g s\n", m.world.dt_s, m.world.time_limit_s);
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
