#pragma once
// Version negotiation: the client's Hello lists every protocol version it
// speaks; the server answers with the highest one both speak (in Challenge),
// or refuses with an Error naming both lists.
#include <cstdint>
#include <span>

#include "common/core/result.hpp"

namespace strider::protocol {

// The highest version in both lists. Error (element "Hello", attribute
// "supported_versions"): "no common protocol version: client supports 2, 3;
// server supports 1".
Result<std::uint16_t> negotiate_version(std::span<const std::uint16_t> client_versions,
                                        std::span<const std::uint16_t> server_versions);

// The versions this build speaks, kMinProtocolVersion..kProtocolVersion.
std::span<const std::uint16_t> supported_versions();

}  // namespace strider::protocol
