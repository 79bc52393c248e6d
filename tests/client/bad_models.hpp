#pragma once
// Model texts a hostile or broken server could send: the short test biped
// with one physically absurd number each (docs/model-format.md
// "Plausibility limits"), and the text the loader's diagnostic contains.
#include <string>
#include <vector>

#include "tests/client/test_models.hpp"

namespace strider::client::testing {

struct BadModel {
  std::string what;
  std::string text;
  std::string diagnostic;  // part of the error text
};

inline std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

inline std::vector<BadModel> bad_models() {
  const std::string base = short_biped_text();
  return {
      {"a 1e-12 s step", replace_first(base, "dt_s=\"1e-4\"", "dt_s=\"1e-12\""),
       "world attribute 'dt_s': implausible: the number of steps per evaluation"},
      {"a 1e-30 kg trunk",
       replace_first(base, "name=\"trunk\" role=\"trunk\" mass_kg=\"50.7144\"", "name=\"trunk\" role=\"trunk\" mass_kg=\"1e-30\""),
       "segment 'trunk' attribute 'mass_kg': implausible: the segment's share of the total mass"},
      {"a 6e10 N muscle", replace_first(base, "pcsa_m2=\"0.0203\" stress_pa=\"300000\"", "pcsa_m2=\"0.0203\" stress_pa=\"3e12\""),
       "muscle 'knee_extensor_left' attribute 'pcsa_m2': implausible: fmax x fibre_length_m / total mass"},
      {"a 1 km wrap cylinder", replace_first(base, "radius_m=\"0.06\"", "radius_m=\"1000\""),
       "attribute 'radius_m': implausible: radius_m / leg length"},
      {"a contact 1e7 times too stiff", replace_first(base, "contact_stiffness_n_m=\"1e5\"", "contact_stiffness_n_m=\"1e12\""),
       "world attribute 'contact_stiffness_n_m': implausible"},
  };
}

}  // namespace strider::client::testing
