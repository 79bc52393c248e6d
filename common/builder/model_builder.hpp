#pragma once
// Species input -> model XML text in the simulator's format
// (docs/model-format.md), following docs/method.md and the rules documented in
// docs/species-format.md. Deterministic: the same input and options give the
// same bytes.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/builder/species_input.hpp"
#include "common/core/result.hpp"

namespace strider::builder {

// Sensitivity overrides (issue: --extensor-mass-percent, --vmax, --stress-pa,
// --flexor-share). A set override replaces the input value and is recorded
// in the model's provenance as a PLACEHOLDER (a sensitivity value, not a
// reproduction).
struct BuildOverrides {
  std::optional<double> extensor_mass_percent;  // % body mass, every joint
  std::optional<double> vmax_fibre_lengths_per_s;
  std::optional<double> stress_pa;
  std::optional<double> flexor_share;           // flexor mass / extensor mass
};

// The overrides by their command-line names (`strider build-model --vmax X`,
// `strider sweep --vary vmax=X`), so both commands accept the same set.
struct OverrideName {
  const char* name;  // without the leading "--"
  std::optional<double> BuildOverrides::*slot;
  const char* help;
};
const std::vector<OverrideName>& override_names();

struct BuildOptions {
  // How the file was made, written to the header comment and to
  // <provenance generated_by>, e.g.
  // "strider build-model models/species/homo.xml -o models/homo.xml".
  std::string command;
  BuildOverrides overrides;
};

// Figures for models/README.md.
struct ModelSummary {
  std::string name;
  std::string taxon;
  double body_mass_kg = 0;
  double leg_length_m = 0;
  std::array<double, 3> segment_length_m{};  // thigh, shank, foot
  double trunk_length_m = 0;
  // hip, knee, ankle extensor then hip, knee, ankle flexor
  std::array<double, 6> fmax_n{};
  int sourced = 0, derived = 0, placeholder = 0;
};

struct BuiltModel {
  std::string xml_text;
  ModelSummary summary;
};

// Every missing, unknown or out-of-range input value is reported, naming the
// value and its line.
Result<BuiltModel> build_model(const SpeciesInput& input, const BuildOptions& options);

// The names of all values the builder reads (docs/species-format.md).
const std::vector<std::string>& known_value_names();

}  // namespace strider::builder
