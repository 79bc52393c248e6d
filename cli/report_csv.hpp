#pragma once
// CSV fields for the report's data files: numbers printed so that they read
// back exactly (the records' numbers, not roundings of them), an empty field
// for a missing value, text quoted when it holds a comma or a quote.
#include <charconv>
#include <optional>
#include <string>
#include <vector>

namespace strider::cli {

// The shortest text that reads back to the same double (fixed or
// scientific, whichever is shorter: "20", not "2e+01").
inline std::string csv_number(std::optional<double> v) {
  if (!v) return std::string();
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, *v);
  return std::string(buf, r.ptr);
}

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
