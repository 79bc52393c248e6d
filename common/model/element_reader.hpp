#pragma once
// Reads the attributes of one XML element of a model file, reporting every
// problem as a Diagnostic that names the file, line, element and attribute.
// Each read also declares the attribute as known; finish() then reports the
// attributes nobody asked for (unknown) and repeated ones.
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <pugixml.hpp>

#include "common/core/diagnostic.hpp"
#include "common/model/source_lines.hpp"

namespace strider::model_detail {

// Where the parsed buffer came from: the name used in diagnostics, the line
// table of the whole text, and the offset of the parsed buffer within it
// (3 when a UTF-8 byte order mark was skipped).
struct SourceContext {
  std::string file;
  std::string_view text;  // the whole input
  SourceLines lines;
  std::size_t base_offset = 0;

  // Line of an element's name, or of the first non-blank character of a
  // text node.

  int line_of(pugi::xml_node node) const;
};

enum class Need { kRequired, kOptional };

// Allowed range of a number; every number must also be finite.
enum class Range {
  kAny,
  kPositive,     // > 0
  kNonNegative,  // >= 0
  kUnit,         // in [0, 1]
};

// A number as read: its value and the text it came from (for messages).
struct NumberText {
  double value = 0;
  std::string text;
};

class ElementReader {
 public:
  ElementReader(const SourceContext& source, pugi::xml_node node, std::string label,
                Diagnostics& out);

  const std::string& label() const { return label_; }
  int line() const { return line_; }
  // Line of the attribute's name, or of the element if the attribute is absent.
  int attribute_line(const char* name) const;
  // True if present; declares the attribute known.
  bool has(const char* name);

  // Required strings must not be empty.
  std::optional<std::string> text(const char* name, Need need);
  std::optional<NumberText> number_text(const char* name, Need need, Range range = Range::kAny);
  std::optional<double> number(const char* name, Need need, Range range = Range::kAny);
  // The value, or `fallback` when absent (or invalid, which is reported).
  double number_or(const char* name, double fallback, Range range = Range::kAny);
  // "true" or "false".
  std::optional<bool> boolean(const char* name, Need need);

  template <class E>
  std::optional<E> choice(const char* name, Need need,
                          std::initializer_list<std::pair<std::string_view, E>> options) {
    const auto value = text(name, need);
    if (!value) return std::nullopt;
    for (const auto& [word, e] : options) {
      if (*value == word) return e;
    }
    std::vector<std::string_view> words;
    for (const auto& option : options) words.push_back(option.first);
    error(name, "must be " + join_alternatives(words) + ", got '" + *value + "'");
    return std::nullopt;
  }

  // An error about attribute `attribute` (at its line) or, with an empty
  // attribute, about the element as a whole (at the element's line).
  void error(std::string_view attribute, std::string message);
  // Reports unknown and duplicated attributes. Call once, after all reads.
  void finish();
  // Number of errors reported through this reader so far.
  std::size_t error_count() const { return errors_; }

  // "a, b or c"
  static std::string join_alternatives(const std::vector<std::string_view>& words);

 private:
  void declare(const char* name);

  const SourceContext& source_;
  pugi::xml_node node_;
  std::string label_;
  Diagnostics& out_;
  int line_ = 0;
  std::vector<std::string> known_;
  std::size_t errors_ = 0;
};

// Formats a computed number for a message ("%.6g"): deterministic text.
std::string format_number(double value);

}  // namespace strider::model_detail
