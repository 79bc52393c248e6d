#pragma once
// The shared cluster token, read the same way by the server and the client:
// the whole file, trailing CR/LF stripped. Refused, naming the file: an
// unreadable file, an empty token, one shorter than kMinTokenBytes.
#include <string>

#include "common/core/result.hpp"

namespace strider::protocol {

inline constexpr std::size_t kMinTokenBytes = 16;

Result<std::string> read_token_file(const std::string& path);

}  // namespace strider::protocol
