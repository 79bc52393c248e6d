#include "common/builder/number_text.hpp"

#include <charconv>
#include <cstdio>

namespace strider::builder {

std::string exact_text(double value) {
  // Shortest round-trip digits; fixed notation in the range people read
  // easily (to_chars' own choice would write 300000 as 3e+05).
  char buf[400];
  const double a = value < 0 ? -value : value;
  const bool fixed = a == 0 || (a >= 1e-5 && a < 1e15);
  const auto r = std::to_chars(buf, buf + sizeof buf, value,
                               fixed ? std::chars_format::fixed : std::chars_format::scientific);
  return std::string(buf, r.ptr);
}

std::string trig_text(double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", value);
  std::string out(buf);
  return out == "-0" ? "0" : out;
}

}  // namespace strider::builder
