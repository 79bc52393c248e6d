#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// A campaign's settings in its JSON (status, list, the record's
// campaign.json), written and read from the one declared list
// (server/store/campaign_fields.hpp) plus its state and morphing optimiser.
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include <nlohmann/json.hpp>

#include "cli/json_output.hpp"  // Json, json_number
#include "common/core/exact_number.hpp"
#include "server/store/campaign_fields.hpp"

namespace strider::cli {

inline void write_campaign_settings(Json& j, const store::CampaignInfo& c) {
  for (const store::CampaignField& f : store::campaign_fields())
    std::visit(
        [&](auto member) {
          const auto& v = c.*member;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::optional<std::string>> || std::is_same_v<T, std::optional<std::int64_t>>) {
            if (v) j[f.json_key] = *v; else j[f.json_key] = nullptr;
          } else if constexpr (std::is_same_v<T, std::uint64_t>) {
            j[f.json_key] = static_cast<long long>(v);
          } else if constexpr (std::is_same_v<T, double>) {
            j[f.json_key] = json_number(v);
          } else {
            j[f.json_key] = v;
          }
        },
        f.member);
  j["state"] = std::string(store::to_string(c.state));
  if (c.morph_optimiser) {
    j["morph_optimiser"] = c.morph_optimiser->kind;
    j["morph_optimiser_params"] = c.morph_optimiser->params;
  } else {
    j["morph_optimiser"] = nullptr;
    j["morph_optimiser_params"] = nullptr;
  }
}

// Reads the settings into c; the first bad field and why, or nothing. A
// paused campaign comes back running (a record is resumed by importing it).
inline std::optional<std::pair<std::string, std::string>> read_campaign_settings(const nlohmann::json& j,
                                                                                 store::CampaignInfo& c) {
  using Problem = std::optional<std::pair<std::string, std::string>>;
  const char* missing = "missing or not a valid value";
  for (const store::CampaignField& f : store::campaign_fields()) {
    const char* k = f.json_key;
    const bool present = j.contains(k) && !j[k].is_null();
    Problem p;
    std::visit(
        [&](auto member) {
          auto& v = c.*member;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::optional<std::string>>) {
            if (!present) v.reset();
            else if (!j[k].is_string()) p = {{k, "not a string or null"}};
            else v = j[k].get<std::string>();
          } else if constexpr (std::is_same_v<T, std::optional<std::int64_t>>) {
            if (!present) v.reset();
            else if (!j[k].is_number_integer() || j[k].get<double>() < f.lo || j[k].get<double>() > f.hi)
              p = {{k, "not an integer in range or null"}};
            else v = j[k].get<std::int64_t>();
          } else if (!present) {
            if (f.required) p = {{k, missing}};  // else: the CampaignInfo default
          } else if constexpr (std::is_same_v<T, std::string>) {
            if (!j[k].is_string()) p = {{k, missing}};
            else v = j[k].get<std::string>();
          } else if constexpr (std::is_same_v<T, double>) {
            if (!j[k].is_number() || !(j[k].get<double>() >= f.lo && j[k].get<double>() <= f.hi))
              p = {{k, "must be a number in [" + exact_number(f.lo) + ", " + exact_number(f.hi) + "]"}};
            else v = j[k].get<double>();
          } else {
            if (!j[k].is_number_integer() || j[k].get<double>() < f.lo || j[k].get<double>() > f.hi) p = {{k, missing}};
            else v = static_cast<T>(j[k].get<long long>());
          }
        },
        f.member);
    if (p) return p;
  }
  const auto state = j.contains("state") && j["state"].is_string()
                         ? store::parse_campaign_state(j["state"].get<std::string>())
                         : std::nullopt;
  if (!state) return Problem{{"state", "missing, or not running, paused, done or cancelled"}};
  c.state = *state == store::CampaignState::paused ? store::CampaignState::running : *state;
  // Records from before morph_optimiser have no such keys: the morphing
  // rounds ran with the campaign's optimiser.
  c.morph_optimiser.reset();
  if (j.contains("morph_optimiser") && !j["morph_optimiser"].is_null()) {
    if (!j["morph_optimiser"].is_string()) return Problem{{"morph_optimiser", "not a string or null"}};
    if (!j.contains("morph_optimiser_params") || !j["morph_optimiser_params"].is_string())
      return Problem{{"morph_optimiser_params", "missing or not a string (morph_optimiser is set)"}};
    c.morph_optimiser = store::CampaignInfo::OptimiserSpec{j["morph_optimiser"].get<std::string>(),
                                                           j["morph_optimiser_params"].get<std::string>()};
  }
  return std::nullopt;
}

}  // namespace strider::cli
