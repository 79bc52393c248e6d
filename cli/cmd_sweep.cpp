// `strider sweep`: the method's sensitivity analysis as campaigns. One
// builder override is varied at a time (the baseline is the species' own
// campaign); each value becomes a model built from the species input with
// that override (PLACEHOLDER provenance) and a campaign of its own, created
// by `strider campaign create` so that it runs, exports and resumes like any
// other (docs/campaigns.md "Sensitivity sweeps").
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/install_paths.hpp"
#include "common/builder/model_builder.hpp"
#include "common/builder/species_input.hpp"

namespace strider::cli {
namespace {

std::string usage() {
  std::string names;
  for (const auto& o : builder::override_names()) names += std::string(names.empty() ? "" : ", ") + o.name;
  return "usage: strider sweep --db FILE --species NAME --vary OVERRIDE=V1[,V2...] [--vary ...]\n"
         "                     [--models-dir DIR] (and the flags of strider campaign create)\n"
         "  One campaign per override value, one override at a time; OVERRIDE is one of the\n"
         "  builder's (" + names + ").\n"
         "  Each variant model is models/species/NAME.xml built with that override (recorded as\n"
         "  PLACEHOLDER provenance) and written to DIR/NAME-OVERRIDE-VALUE.xml (default DIR: the\n"
         "  database's folder); its campaign is named NAME-OVERRIDE-VALUE, the folder its record\n"
         "  belongs in (results/NAME-OVERRIDE-VALUE/, read by strider report for Figure 4).\n"
         "  Prints each campaign's id, one per line, as strider campaign create does.\n";
}

constexpr CommandErrors kErrors{"sweep"};
int fail(const std::string& message, int status = 2) { return kErrors.fail(message, status); }

struct Variant {
  const builder::OverrideName* override_name;
  std::string value_text;  // as given, so the name reads as the user wrote it
  double value;
};

const builder::OverrideName* find_override(const std::string& name) {
  for (const auto& o : builder::override_names())
    if (name == o.name) return &o;
  return nullptr;
}

// "vmax=4,12" -> two variants, or an error naming the bad part.
bool parse_vary(const std::string& text, std::vector<Variant>* out, std::string* error) {
  const auto eq = text.find('=');
  const builder::OverrideName* o = eq == std::string::npos ? nullptr : find_override(text.substr(0, eq));
  if (!o) {
    *error = "--vary '" + text + "': expected OVERRIDE=V1[,V2...] with OVERRIDE one of the builder's overrides\n" + usage();
    return false;
  }
  std::string values = text.substr(eq + 1);
  std::size_t start = 0;
  do {
    const auto comma = values.find(',', start);
    const std::string v = values.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !std::isfinite(x) || x <= 0) {
      *error = "--vary " + std::string(o->name) + ": '" + v + "' is not a positive number";
      return false;
    }
    out->push_back({o, v, x});
    start = comma == std::string::npos ? std::string::npos : comma + 1;
  } while (start != std::string::npos);
  return true;
}

int run(const std::vector<std::string>& args) {
  // Its own flags; every other argument is passed on to campaign create.
  const flags::ParsedFlags a = flags::parse_flags(std::span(args).subspan(args.empty() ? 0 : 1),
                                                  {{"--db", "--species", "--models-dir"}, {"--help", "-h"}, {"--vary"}});
  if (a.has("--help") || a.has("-h")) {
    std::fputs(usage().c_str(), stdout);
    return 0;
  }
  if (a.problem) return fail(cli::describe(*a.problem) + "\n" + usage());
  for (const std::string& passed_flag : a.extras)
    if (passed_flag == "--model" || passed_flag == "--name") return fail(passed_flag + " is set by the sweep for each variant");
  const std::string db = a.value("--db").value_or(""), species = a.value("--species").value_or("");
  std::string models_dir = a.value("--models-dir").value_or("");
  const std::vector<std::string>& passed = a.extras;
  std::vector<Variant> variants;
  if (a.lists.count("--vary"))
    for (const std::string& v : a.lists.at("--vary")) {
      std::string error;
      if (!parse_vary(v, &variants, &error)) return fail(error);
    }
  if (db.empty() || species.empty() || variants.empty())
    return fail("need --db, --species and at least one --vary\n" + usage());
  std::set<std::string> names;
  for (const Variant& v : variants)
    if (!names.insert(std::string(v.override_name->name) + "=" + v.value_text).second)
      return fail("--vary " + std::string(v.override_name->name) + "=" + v.value_text + " given twice");

  const auto candidates = model_candidates(executable_dir(), species, "species/");
  const auto input_path = first_existing(candidates);
  if (!input_path) return fail("no species input for '" + species + "'; looked for " + joined(candidates));
  auto input = builder::load_species_file(*input_path);
  if (!input) {
    std::fputs(to_string(input.errors()).c_str(), stderr);
    return 1;
  }
  const std::string base = service::lower(species);
  // Named as in the repository, so the model does not depend on where it was built.
  input.value().source_file = "models/species/" + base + ".xml";
  if (models_dir.empty()) models_dir = dirname_of(db);
  std::error_code ec;
  std::filesystem::create_directories(models_dir, ec);

  const Command* campaign = nullptr;
  for (const Command& c : commands())
    if (c.name == "campaign") campaign = &c;
  if (!campaign) return fail("this build has no campaign command");
  for (const Variant& v : variants) {
    const std::string name = base + "-" + v.override_name->name + "-" + v.value_text;
    const std::string file = name + ".xml";
    builder::BuildOptions options;
    // The equivalent build-model command, so the variant can be rebuilt by hand
    // and its content (hence its hash) does not depend on local paths.
    options.command = "strider build-model " + input.value().source_file + " -o " + file + " --" +
                      v.override_name->name + " " + v.value_text;
    options.overrides.*(v.override_name->slot) = v.value;
    const auto built = builder::build_model(input.value(), options);
    if (!built) {
      std::fprintf(stderr, "strider sweep: %s:\n%s", name.c_str(), to_string(built.errors()).c_str());
      return 1;
    }
    const std::string path = models_dir + "/" + file;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << built->xml_text;
    out.close();
    if (!out) return fail("cannot write '" + path + "'");
    std::vector<std::string> create = {"campaign", "create", "--db", db, "--model", path, "--name", name};
    create.insert(create.end(), passed.begin(), passed.end());
    std::fflush(stdout);
    if (const int status = campaign->run(create); status != 0) return status;
    std::fflush(stdout);
    std::fprintf(stderr, "strider sweep: campaign '%s' (model %s)\n", name.c_str(), path.c_str());
  }
  return 0;
}

const bool kRegistered = register_command(
    {"sweep", "sensitivity: one campaign per builder override value (strider report, Figure 4)", &run});

}  // namespace
}  // namespace strider::cli
