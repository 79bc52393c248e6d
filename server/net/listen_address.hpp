#pragma once
// "ADDR:PORT" for --listen: an IPv4 address or a bracketed IPv6 address
// ("[::1]:7000"), and a port 0..65535 (0: any free port).
#include <boost/asio/ip/tcp.hpp>
#include <string>
#include <string_view>

#include "common/core/result.hpp"

namespace strider::server {

Result<boost::asio::ip::tcp::endpoint> parse_listen_address(std::string_view text);
// "127.0.0.1:7000", "[::1]:7000".
std::string endpoint_text(const boost::asio::ip::tcp::endpoint& endpoint);

}  // namespace strider::server
