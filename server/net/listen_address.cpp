#include "server/net/listen_address.hpp"

#include <charconv>

namespace strider::server {

Result<boost::asio::ip::tcp::endpoint> parse_listen_address(std::string_view text) {
  using R = Result<boost::asio::ip::tcp::endpoint>;
  auto fail = [&](const std::string& why) {
    return R::failure(Diagnostic{"--listen", 0, "", "", "'" + std::string(text) + "': " + why});
  };
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos) return fail("expected ADDR:PORT, e.g. 127.0.0.1:7000");
  std::string_view host = text.substr(0, colon);
  const std::string_view port_text = text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || ec != std::errc() || end != port_text.data() + port_text.size() || port > 65535)
    return fail("port must be a number from 0 to 65535");
  boost::system::error_code error;
  const auto address = boost::asio::ip::make_address(std::string(host), error);
  if (error) return fail("'" + std::string(host) + "' is not an IP address");
  return boost::asio::ip::tcp::endpoint(address, static_cast<unsigned short>(port));
}

std::string endpoint_text(const boost::asio::ip::tcp::endpoint& endpoint) {
  const auto a = endpoint.address();
  const std::string host = a.is_v6() ? "[" + a.to_string() + "]" : a.to_string();
  return host + ":" + std::to_string(endpoint.port());
}

}  // namespace strider::server
