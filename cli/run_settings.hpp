#pragma once
// The evaluation settings a run is created with (--dt, --robust,
// --step-robust, --fall-penalty, --good-quality-distance), shared by
// `strider run create`, `strider campaign create` and `strider local`.
// They become a variant of the species model (common/model/model_variant.hpp):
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

// The value of a number flag within [lo, hi] (lo excluded when lo_open):
// nothing when the flag is absent, an error text naming it when invalid.
inline Result<std::optional<double>> number_flag(const ParsedArgs& a, const char* flag, double lo, bool lo_open,
                                                 double hi, const char* range, const std::string& command) {
  const auto text = a.value(flag);
  if (!text) return std::optional<double>();
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(text->c_str(), &end);
  const bool above = lo_open ? d > lo : d >= lo;
  if (text->empty() || *end != '\0' || errno != 0 || !std::isfinite(d) || !above || d > hi)
    return Result<std::optional<double>>::failure(
        Diagnostic{command, 0, "", "", std::string(flag) + " '" + *text + "' must be a number in " + range});
  return std::optional<double>(d);
}

// The variant the flags ask for (empty when none given), or an error text
// naming the flag.
inline Result<ModelVariant> run_settings(const ParsedArgs& a, const std::string& command) {
  const auto dt = number_flag(a, "--dt", 0.0, true, 0.1, "(0, 0.1]", command);
  const auto robust = number_flag(a, "--robust", 0.0, false, 0.5, "[0, 0.5]", command);
  const auto penalty = number_flag(a, "--fall-penalty", 0.0, false, 10.0, "[0, 10]", command);
  const auto bar = number_flag(a, "--good-quality-distance", 0.0, true, kMaxGoodQualityDistanceM, "(0, 1000]", command);
  for (const auto* r : {&dt, &robust, &penalty, &bar})
    if (!r->ok()) return r->errors();
  ModelVariant v;
  v.dt_s = dt.value();
  if (robust.value() && *robust.value() > 0) v.start_speed_factors = robust_start_speed_factors(*robust.value());
  if (a.has("--step-robust")) v.step_factors = std::vector<double>{1.0, 0.5};
  v.fall_penalty_fraction = penalty.value();
  v.good_quality_distance_m = bar.value();
  v.reason = command;
  for (const char* f : {"--dt", "--robust", "--fall-penalty", "--good-quality-distance"})
    if (const auto t = a.value(f)) v.reason += std::string(" ") + f + " " + *t;
  if (a.has("--step-robust")) v.reason += " --step-robust";
  return v;
}

}  // namespace strider::cli
