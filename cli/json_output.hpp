#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// JSON command output, with nlohmann-json: objects keep their keys in the
// order they are written (the documented order), numbers print in their
// shortest form that reads back exactly, and a number that is absent or not
// finite is null.
#include <cmath>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace strider::cli {

using Json = nlohmann::ordered_json;

inline Json json_number(std::optional<double> value) {
  return value && std::isfinite(*value) ? Json(*value) : Json(nullptr);
}

// One line of output; bytes that are not UTF-8 (a name read from a file)
// are replaced rather than aborting the command.
inline std::string json_text(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace strider::cli
