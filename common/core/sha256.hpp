#pragma once
// SHA-256 (OpenSSL) as lowercase hex: the content hash of model text, the
// same on every machine for the same bytes.
#include <string>
#include <string_view>

namespace strider {

std::string sha256_hex(std::string_view bytes);

}  // namespace strider
