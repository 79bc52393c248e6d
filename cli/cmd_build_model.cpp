// `strider build-model SPECIES.xml -o MODEL.xml [overrides]`: builds a model
// file from a species input (common/builder, docs/species-format.md).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "cli/command_registry.hpp"
#include "common/builder/model_builder.hpp"
#include "common/builder/number_text.hpp"
#include "common/builder/species_input.hpp"

namespace {

std::string usage() {
  std::string u =
      "usage: strider build-model SPECIES.xml -o MODEL.xml [options]\n"
      "  -o PATH                      output model file (required)\n";
  for (const auto& o : strider::builder::override_names()) {
    char line[160];
    std::snprintf(line, sizeof line, "  --%-26s %s\n", (std::string(o.name) + " X").c_str(), o.help);
    u += line;
  }
  return u +
         "  --summary                    also print a models/README.md table row to stdout\n"
         "Overrides replace the input's value and are listed as PLACEHOLDER provenance.\n";
}

// The override named by flag `a` ("--vmax"), or nothing.
const strider::builder::OverrideName* override_flag(const std::string& a) {
  for (const auto& o : strider::builder::override_names())
    if (a == std::string("--") + o.name) return &o;
  return nullptr;
}

std::optional<double> parse_number(const std::string& s) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || errno != 0 || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string force_text(double n) {
  char buf[64];
  if (n >= 1e4) std::snprintf(buf, sizeof buf, "%.0f", n);
  else std::snprintf(buf, sizeof buf, "%.1f", n);
  return buf;
}

int run(const std::vector<std::string>& args) {
  std::string input_path, output_path;
  std::string command = "strider build-model";
  strider::builder::BuildOverrides overrides;
  bool summary = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::fputs(usage().c_str(), stdout);
      return 0;
    }
    if (a == "--summary") {
      summary = true;
      continue;
    }
    const strider::builder::OverrideName* override_name = override_flag(a);
    if (a == "-o" || override_name) {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "strider build-model: %s needs a value\n%s", a.c_str(), usage().c_str());
        return 2;
      }
      const std::string v = args[++i];
      command += " " + a + " " + v;
      if (a == "-o") {
        output_path = v;
        continue;
      }
      const auto number = parse_number(v);
      if (!number || *number <= 0) {
        std::fprintf(stderr, "strider build-model: %s: '%s' is not a positive number\n", a.c_str(), v.c_str());
        return 2;
      }
      overrides.*(override_name->slot) = number;
      continue;
    }
    if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "strider build-model: unknown option '%s'\n%s", a.c_str(), usage().c_str());
      return 2;
    }
    if (!input_path.empty()) {
      std::fprintf(stderr, "strider build-model: more than one input file\n%s", usage().c_str());
      return 2;
    }
    input_path = a;
  }
  if (input_path.empty() || output_path.empty()) {
    std::fprintf(stderr, "strider build-model: need an input file and -o OUTPUT\n%s", usage().c_str());
    return 2;
  }
  // The command as recorded in the model: input first, then options in the
  // order given.
  command = "strider build-model " + input_path + command.substr(std::string("strider build-model").size());

  const auto input = strider::builder::load_species_file(input_path);
  if (!input) {
    std::fputs(strider::to_string(input.errors()).c_str(), stderr);
    return 1;
  }
  strider::builder::BuildOptions options;
  options.command = command;
  options.overrides = overrides;
  const auto built = strider::builder::build_model(input.value(), options);
  if (!built) {
    std::fputs(strider::to_string(built.errors()).c_str(), stderr);
    return 1;
  }
  std::ofstream out(output_path, std::ios::binary | std::ios::trunc);
  out << built->xml_text;
  out.close();
  if (!out) {
    std::fprintf(stderr, "strider build-model: cannot write '%s'\n", output_path.c_str());
    return 1;
  }
  if (summary) {
    const auto& s = built->summary;
    std::printf("| %s (*%s*) | %s | %s | %s / %s / %s | %s | %s / %s / %s | %s / %s / %s | %d / %d / %d |\n",
                s.name.c_str(), s.taxon.c_str(), strider::builder::exact_text(s.body_mass_kg).c_str(),
                strider::builder::exact_text(s.leg_length_m).c_str(), fixed(s.segment_length_m[0], 3).c_str(),
                fixed(s.segment_length_m[1], 3).c_str(), fixed(s.segment_length_m[2], 3).c_str(),
                fixed(s.trunk_length_m, 3).c_str(), force_text(s.fmax_n[0]).c_str(),
                force_text(s.fmax_n[1]).c_str(), force_text(s.fmax_n[2]).c_str(), force_text(s.fmax_n[3]).c_str(),
                force_text(s.fmax_n[4]).c_str(), force_text(s.fmax_n[5]).c_str(), s.sourced, s.derived,
                s.placeholder);
  }
  return 0;
}

const bool kRegistered = strider::cli::register_command(
    {"build-model", "build a model file from a species input (models/species/*.xml)", &run});

}  // namespace
