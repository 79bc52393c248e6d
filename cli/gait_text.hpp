#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// A gait's stride as the text outputs show it (`strider simulate`, the end
// of `strider local`): one "label  value" line per metric, the labels
// padded to the command's column width.
#include <cstdio>

#include "common/sim/evaluation.hpp"

namespace strider::cli {

inline void print_stride_lines(const sim::EvaluationResult& e, int label_width) {
  std::printf("%-*s%.4g m\n", label_width, "stride length", e.stride_length_m);
  std::printf("%-*s%.4g m\n", label_width, "leg length h", e.leg_length_m);
  std::printf("%-*s%.4g\n", label_width, "l/h", e.relative_stride);
  std::printf("%-*s%.4g\n", label_width, "Froude u^2/gh", e.froude);
  std::printf("%-*s%.4g\n", label_width, "duty factor", e.duty_factor);
}

}  // namespace strider::cli
