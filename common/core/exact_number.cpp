#include "common/core/exact_number.hpp"

#include <charconv>
#include <cmath>

namespace strider {

std::string exact_number(double v) {
  if (std::isnan(v)) return "nan";  // whatever its sign bit
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace strider
