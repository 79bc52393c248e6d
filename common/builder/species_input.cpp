#include "common/builder/species_input.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include <pugixml.hpp>

namespace strider::builder {
namespace {

// 1-based line of a byte offset into the text.
int line_of(std::string_view text, std::ptrdiff_t offset) {
  if (offset < 0) return 0;
  const auto end = text.begin() + std::min<std::ptrdiff_t>(offset, static_cast<std::ptrdiff_t>(text.size()));
  return 1 + static_cast<int>(std::count(text.begin(), end, '\n'));
}

bool parse_double(const char* s, double& out) {
  if (s == nullptr || *s == '\0') return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s, &end);
  return errno == 0 && end != s && *end == '\0' && std::isfinite(out);
}

}  // namespace

bool SpeciesInput::has(const std::string& n) const {
  return std::any_of(values.begin(), values.end(), [&](const SpeciesValue& v) { return v.name == n; });
}

const SpeciesValue& SpeciesInput::entry(const std::string& n) const {
  return *std::find_if(values.begin(), values.end(), [&](const SpeciesValue& v) { return v.name == n; });
}

Result<SpeciesInput> parse_species_text(std::string_view xml_text, std::string source_name) {
  Diagnostics errors;
  auto fail = [&](int line, std::string element, std::string attribute, std::string message) {
    errors.push_back({source_name, line, std::move(element), std::move(attribute), std::move(message)});
  };
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(xml_text.data(), xml_text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    fail(line_of(xml_text, parsed.offset), "", "", std::string("XML error: ") + parsed.description());
    return errors;
  }
  const pugi::xml_node root = doc.document_element();
  const int root_line = line_of(xml_text, root.offset_debug());
  SpeciesInput input;
  input.source_file = source_name;
  if (std::string(root.name()) != "species") {
    fail(root_line, root.name(), "", "root element must be <species>");
    return errors;
  }
  for (const pugi::xml_attribute a : root.attributes()) {
    const std::string an = a.name();
    if (an == "format_version") {
      if (std::string(a.value()) != "1") fail(root_line, "species", an, "must be 1");
    } else if (an == "name") {
      input.name = a.value();
    } else if (an == "taxon") {
      input.taxon = a.value();
    } else {
      fail(root_line, "species", an, "unknown attribute");
    }
  }
  if (root.attribute("format_version").empty()) fail(root_line, "species", "format_version", "missing");
  if (input.name.empty()) fail(root_line, "species", "name", "missing or empty");
  std::set<std::string> seen;
  for (const pugi::xml_node node : root.children()) {
    if (node.type() != pugi::node_element) continue;
    const int line = line_of(xml_text, node.offset_debug());
    if (std::string(node.name()) != "value") {
      fail(line, node.name(), "", "unknown element (expected <value>)");
      continue;
    }
    SpeciesValue v;
    v.line = line;
    v.name = node.attribute("name").value();
    const std::string element = v.name.empty() ? std::string("value") : "value '" + v.name + "'";
    for (const pugi::xml_attribute a : node.attributes()) {
      const std::string an = a.name();
      if (an != "name" && an != "value" && an != "status" && an != "note") fail(line, element, an, "unknown attribute");
    }
    if (v.name.empty()) fail(line, element, "name", "missing or empty");
    else if (!seen.insert(v.name).second) fail(line, element, "name", "duplicate value name");
    if (!parse_double(node.attribute("value").as_string(nullptr), v.value)) {
      fail(line, element, "value", "missing or not a finite number");
    }
    v.status = node.attribute("status").value();
    if (v.status != "SOURCED" && v.status != "DERIVED" && v.status != "PLACEHOLDER") {
      fail(line, element, "status", "must be SOURCED, DERIVED or PLACEHOLDER");
    }
    v.note = node.attribute("note").value();
    if (v.note.empty()) fail(line, element, "note", "missing or empty (name the source, rule or reason)");
    input.values.push_back(std::move(v));
  }
  if (!errors.empty()) return errors;
  return input;
}

Result<SpeciesInput> load_species_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<SpeciesInput>::failure({path, 0, "", "", "cannot read file"});
  std::ostringstream text;
  text << in.rdbuf();
  return parse_species_text(text.str(), path);
}

}  // namespace strider::builder
