#pragma once
// CSV fields for the report's data files: numbers printed so that they read
// back exactly (the records' numbers, not roundings of them), an empty field
// for a missing value, text quoted when it holds a comma or a quote.
#include <optional>
#include <string>
#include <vector>

#include "common/core/exact_number.hpp"

namespace strider::cli {

// A value exactly (common/core/exact_number.hpp); empty when there is none.
inline std::string csv_number(std::optional<double> v) { return v ? exact_number(*v) : std::string(); }

inline std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

inline std::string csv_row(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + fields[i];
  return s + "\n";
}

}  // namespace strider::cli
