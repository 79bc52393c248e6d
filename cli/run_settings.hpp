#pragma once
// The evaluation settings a run is created with (--dt, --robust,
// --step-robust, --fall-penalty), shared by `strider run create` and `strider local`. They
// become a variant of the species model (common/model/model_variant.hpp):
// the run's model is that variant, so every client, the verifier included,
// evaluates under exactly these settings.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include "cli/args.hpp"
#include "common/model/model_variant.hpp"

namespace strider::cli {

// The variant the flags ask for (empty when none given), or an error text
// naming the flag.
inline Result<ModelVariant> run_settings(const ParsedArgs& a, const std::string& command) {
  ModelVariant v;
  auto number = [&](const char* flag, double lo, double hi, bool lo_open,
                    const char* range) -> std::optional<std::string> {
    const auto text = a.value(flag);
    if (!text) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(text->c_str(), &end);
    const bool in = lo_open ? d > lo : d >= lo;
    if (text->empty() || *end != '\0' || errno != 0 || !std::isfinite(d) || !in || d > hi)
      return std::string(flag) + " '" + *text + "' must be a number in " + range;
    if (std::string(flag) == "--dt") v.dt_s = d;
    else if (std::string(flag) == "--fall-penalty") v.fall_penalty_fraction = d;
    else if (d > 0) v.start_speed_factors = robust_start_speed_factors(d);
    return std::nullopt;
  };
  for (auto e : {number("--dt", 0.0, 0.1, true, "(0, 0.1]"), number("--robust", 0.0, 0.5, false, "[0, 0.5]"),
                 number("--fall-penalty", 0.0, 10.0, false, "[0, 10]")})
    if (e) return Result<ModelVariant>::failure(Diagnostic{command, 0, "", "", *e});
  if (a.has("--step-robust")) v.step_factors = std::vector<double>{1.0, 0.5};
  v.reason = command;
  for (const char* f : {"--dt", "--robust", "--fall-penalty"})
    if (const auto t = a.value(f)) v.reason += std::string(" ") + f + " " + *t;
  if (a.has("--step-robust")) v.reason += " --step-robust";
  return v;
}

}  // namespace strider::cli
