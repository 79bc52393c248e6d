#include "common/model/element_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <system_error>

namespace strider::model_detail {

namespace {

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

int SourceContext::line_of(pugi::xml_node node) const {
  const std::ptrdiff_t offset = node.offset_debug();
  if (offset < 0) return 0;
  std::size_t at = base_offset + static_cast<std::size_t>(offset);
  if (node.type() == pugi::node_pcdata) {
    while (at < text.size() && (text[at] == ' ' || text[at] == '\t' || text[at] == '\r' || text[at] == '\n')) ++at;
  }
  return lines.line_at(at);
}

ElementReader::ElementReader(const SourceContext& source, pugi::xml_node node, std::string label,
                             Diagnostics& out)
    : source_(source), node_(node), label_(std::move(label)), out_(out), line_(source.line_of(node)) {}

int ElementReader::attribute_line(const char* name) const {
  const pugi::xml_attribute attr = node_.attribute(name);
  const std::ptrdiff_t node_offset = node_.offset_debug();
  if (!attr || node_offset < 0) return line_;
  // Attribute names point into the same parsed buffer as the element's name,
  // after it; anything else (never expected) falls back to the element line.
  const std::ptrdiff_t delta = attr.name() - node_.name();
  if (delta <= 0) return line_;
  return source_.lines.line_at(source_.base_offset + static_cast<std::size_t>(node_offset + delta));
}

void ElementReader::declare(const char* name) {
  if (std::find(known_.begin(), known_.end(), name) == known_.end()) known_.emplace_back(name);
}

bool ElementReader::has(const char* name) {
  declare(name);
  return static_cast<bool>(node_.attribute(name));
}

void ElementReader::error(std::string_view attribute, std::string message) {
  ++errors_;
  const char* name = attribute.empty() ? nullptr : attribute.data();
  Diagnostic d;
  d.file = source_.file;
  d.line = name != nullptr ? attribute_line(std::string(attribute).c_str()) : line_;
  d.element = label_;
  d.attribute = std::string(attribute);
  d.message = std::move(message);
  out_.push_back(std::move(d));
}

std::optional<std::string> ElementReader::text(const char* name, Need need) {
  declare(name);
  const pugi::xml_attribute attr = node_.attribute(name);
  if (!attr) {
    if (need == Need::kRequired) error(name, "missing required attribute");
    return std::nullopt;
  }
  std::string value = attr.value();
  if (value.empty() && need == Need::kRequired) {
    error(name, "must not be empty");
    return std::nullopt;
  }
  return value;
}

std::optional<NumberText> ElementReader::number_text(const char* name, Need need, Range range) {
  const auto raw = text(name, need);
  if (!raw) return std::nullopt;
  std::string_view s = trim(*raw);
  if (s.size() >= 2 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  double value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value, std::chars_format::general);
  if (s.empty() || end != s.data() + s.size() || ec == std::errc::invalid_argument) {
    error(name, "not a number: '" + *raw + "'");
    return std::nullopt;
  }
  if (ec == std::errc::result_out_of_range) {
    error(name, "number out of range: '" + *raw + "'");
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    error(name, "must be finite, got '" + *raw + "'");
    return std::nullopt;
  }
  const char* rule = nullptr;
  switch (range) {
    case Range::kAny: break;
    case Range::kPositive: if (!(value > 0)) rule = "must be > 0"; break;
    case Range::kNonNegative: if (!(value >= 0)) rule = "must be >= 0"; break;
    case Range::kUnit: if (!(value >= 0 && value <= 1)) rule = "must be in [0, 1]"; break;
  }
  if (rule != nullptr) {
    error(name, std::string(rule) + ", got '" + *raw + "'");
    return std::nullopt;
  }
  return NumberText{value, *raw};
}

std::optional<double> ElementReader::number(const char* name, Need need, Range range) {
  const auto n = number_text(name, need, range);
  if (!n) return std::nullopt;
  return n->value;
}

double ElementReader::number_or(const char* name, double fallback, Range range) {
  return number(name, Need::kOptional, range).value_or(fallback);
}

std::optional<bool> ElementReader::boolean(const char* name, Need need) {
  return choice<bool>(name, need, {{"true", true}, {"false", false}});
}

void ElementReader::finish() {
  std::set<std::string> seen;
  for (const pugi::xml_attribute attr : node_.attributes()) {
    const std::string name = attr.name();
    // Report at the repeated attribute's own line, not the first one's.
    const std::ptrdiff_t node_offset = node_.offset_debug();
    const std::ptrdiff_t delta = attr.name() - node_.name();
    const int line = (node_offset >= 0 && delta > 0)
                         ? source_.lines.line_at(source_.base_offset + static_cast<std::size_t>(node_offset + delta))
                         : line_;
    const char* message = nullptr;
    if (!seen.insert(name).second) {
      message = "duplicate attribute";
    } else if (std::find(known_.begin(), known_.end(), name) == known_.end()) {
      message = "unknown attribute";
    }
    if (message != nullptr) {
      ++errors_;
      out_.push_back(Diagnostic{source_.file, line, label_, name, message});
    }
  }
}

std::string ElementReader::join_alternatives(const std::vector<std::string_view>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += (i + 1 == words.size()) ? " or " : ", ";
    out += words[i];
  }
  return out;
}

std::string format_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace strider::model_detail
