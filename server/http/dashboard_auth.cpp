#include "server/http/dashboard_auth.hpp"

#include <boost/asio/ip/address.hpp>
#include <cctype>

namespace strider::server::http {

bool constant_time_equal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

bool is_loopback_host(std::string_view host) {
  // Drop the port: after the closing bracket of an IPv6 literal, or after
  // the only colon of a name or IPv4 address.
  std::string_view name = host;
  if (!name.empty() && name.front() == '[') {
    const auto close = name.find(']');
    if (close == std::string_view::npos) return false;
    name = name.substr(1, close - 1);
  } else if (const auto colon = name.find(':'); colon != std::string_view::npos) {
    if (name.find(':', colon + 1) != std::string_view::npos) return false;
    name = name.substr(0, colon);
  }
  std::string lower;
  for (char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "localhost") return true;
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address(lower, ec);
  return !ec && address.is_loopback();
}

bool authorized(const HttpRequest& request, const AuthPolicy& policy) {
  if (policy.loopback_without_token && request.peer_loopback && is_loopback_host(request.host)) return true;
  if (!policy.token) return false;
  constexpr std::string_view kScheme = "Bearer ";
  std::string_view given = request.authorization;
  if (given.size() <= kScheme.size()) return false;
  for (std::size_t i = 0; i < kScheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(given[i])) != std::tolower(static_cast<unsigned char>(kScheme[i])))
      return false;
  given.remove_prefix(kScheme.size());
  return constant_time_equal(given, *policy.token);
}

}  // namespace strider::server::http
