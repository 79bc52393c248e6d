#include "common/core/diagnostic.hpp"

namespace strider {

std::string Diagnostic::str() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!element.empty()) out += element;
  if (!attribute.empty()) out += (element.empty() ? "" : " ") + std::string("attribute '") + attribute + "'";
  if (!element.empty() || !attribute.empty()) out += ": ";
  out += message;
  return out;
}

std::string to_string(const Diagnostics& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics) out += d.str() + "\n";
  return out;
}

}  // namespace strider
