#pragma once
// The shared cluster token: the whole file, trailing newline characters
// stripped. An empty token or one shorter than kMinTokenBytes is refused.
#include <string>

#include "common/core/result.hpp"

namespace strider::server {

inline constexpr std::size_t kMinTokenBytes = 16;

Result<std::string> read_token_file(const std::string& path);

}  // namespace strider::server
