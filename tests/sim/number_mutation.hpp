#pragma once
// Mutates the numbers of a valid model text, not its bytes: finds every
// attribute value that is one number and replaces it with an extreme
// variant (scaled by 1e-30 ... 1e30, negated, zero, the largest and
// smallest doubles). A byte fuzzer mostly breaks the XML; this keeps the
// file valid and probes the physics (docs/model-format.md "Plausibility
// limits"). Used by the sweep test and the fuzz_model_numbers target.
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace strider::test {

struct NumberSpan {
  std::size_t begin = 0, end = 0;  // the value's characters, inside the quotes
  double value = 0;
};

// Every attribute value of `text` that is exactly one number.
inline std::vector<NumberSpan> find_numbers(std::string_view text) {
  std::vector<NumberSpan> out;
  for (std::size_t at = text.find("=\""); at != std::string_view::npos; at = text.find("=\"", at + 2)) {
    const std::size_t begin = at + 2, end = text.find('"', begin);
    if (end == std::string_view::npos) break;
    const std::string value(text.substr(begin, end - begin));
    if (value.empty() || value.size() > 40) continue;
    char* stop = nullptr;
    const double v = std::strtod(value.c_str(), &stop);
    if (stop != value.c_str() + value.size()) continue;
    out.push_back({begin, end, v});
  }
  return out;
}

inline constexpr std::size_t kNumberMutations = 12;

// Mutation `kind` (mod kNumberMutations) of the number at `span`.
inline std::string mutate_number(std::string_view text, const NumberSpan& span, std::size_t kind) {
  static constexpr double kScale[] = {1e-30, 1e-12, 1e-4, 0.01, 100, 1e4, 1e12, 1e30};
  double v = span.value;
  const char* literal = nullptr;
  switch (kind % kNumberMutations) {
    case 8: v = -v; break;
    case 9: v = 0; break;
    case 10: literal = "1.7976931348623157e308"; break;
    case 11: literal = "4.9406564584124654e-324"; break;
    default: v *= kScale[kind % kNumberMutations]; break;
  }
  char buffer[40];
  if (literal == nullptr) std::snprintf(buffer, sizeof buffer, "%.17g", v);
  std::string out(text.substr(0, span.begin));
  out += literal != nullptr ? literal : buffer;
  out += text.substr(span.end);
  return out;
}

}  // namespace strider::test
