#pragma once
// A species input file (docs/species-format.md): named numbers, each with its
// provenance (SOURCED, DERIVED or PLACEHOLDER and a note naming the source,
// the rule or the reason). The builder turns it into a model file.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/core/result.hpp"

namespace strider::builder {

struct SpeciesValue {
  std::string name;
  double value = 0;
  std::string status;  // SOURCED, DERIVED or PLACEHOLDER
  std::string note;    // source (SOURCED), rule (DERIVED) or reason (PLACEHOLDER)
  int line = 0;        // 1-based line in the input file
};

struct SpeciesInput {
  std::string name;        // model name, e.g. "dromaius"
  std::string taxon;       // e.g. "Dromaius novaehollandiae"
  std::string source_file; // as given to the parser (diagnostics)
  std::vector<SpeciesValue> values;  // file order

  // Precondition for value()/entry(): has(name).
  bool has(const std::string& name) const;
  const SpeciesValue& entry(const std::string& name) const;
  double value(const std::string& name) const { return entry(name).value; }
};

// Parses the XML text; every problem (unknown element or attribute, bad
// number, bad status, empty note, duplicate name) is reported with its line.
// `source_name` is used in diagnostics (normally the file path).
Result<SpeciesInput> parse_species_text(std::string_view xml_text, std::string source_name);

// Reads and parses a file; an unreadable file is a diagnostic.
Result<SpeciesInput> load_species_file(const std::string& path);

}  // namespace strider::builder
