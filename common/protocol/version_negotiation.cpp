#include "common/protocol/version_negotiation.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "common/protocol/frame.hpp"

namespace strider::protocol {
namespace {

std::string join(std::span<const std::uint16_t> versions) {
  if (versions.empty()) return "none";
  std::string s;
  for (std::size_t i = 0; i < versions.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(versions[i]);
  }
  return s;
}

}  // namespace

Result<std::uint16_t> negotiate_version(std::span<const std::uint16_t> client_versions,
                                        std::span<const std::uint16_t> server_versions) {
  std::uint16_t best = 0;
  for (std::uint16_t v : client_versions)
    if (v > best && std::find(server_versions.begin(), server_versions.end(), v) != server_versions.end())
      best = v;
  if (best != 0) return best;
  Diagnostic d;
  d.element = "Hello";
  d.attribute = "supported_versions";
  d.message = "no common protocol version: client supports " + join(client_versions) +
              "; server supports " + join(server_versions);
  return Result<std::uint16_t>::failure(std::move(d));
}

std::span<const std::uint16_t> supported_versions() {
  static const auto kVersions = [] {
    std::array<std::uint16_t, kProtocolVersion - kMinProtocolVersion + 1> v{};
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint16_t>(kMinProtocolVersion + i);
    return v;
  }();
  return kVersions;
}

}  // namespace strider::protocol
