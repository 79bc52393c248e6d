#pragma once
// The `key = value` text form shared by the optimisers' parameter structs
// (GaParams, CmaesParams): one pair per line, '#' starts a comment, keys in
// any order, each at most once. Doubles are written in the shortest form that
// reads back to the same bits, so stored parameters are exact.
#include <functional>
#include <map>
#include <string>
#include <string_view>

#include "common/core/diagnostic.hpp"

namespace strider::opt {

// Parses one value into its field; false if the text is not a valid value.
using ParamSetter = std::function<bool(std::string_view)>;

ParamSetter int_param(int& field);
ParamSetter double_param(double& field);  // finite values only

// Applies every line of `text` through `keys`; diagnostics (unknown key,
// given twice, invalid value, not a pair) carry `source` and the line number.
Diagnostics parse_params_text(std::string_view text, std::string_view source,
                              const std::map<std::string_view, ParamSetter>& keys);

}  // namespace strider::opt
