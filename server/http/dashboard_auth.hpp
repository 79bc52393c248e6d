#pragma once
// Who may read the dashboard's API: a request carrying the cluster token as
// "Authorization: Bearer TOKEN" (the page sends what its login form was
// given), or, only if the operator asked for it, any request from a loopback
// peer that also names a loopback host (so a web page elsewhere cannot reach
// it through DNS rebinding).
#include <optional>
#include <string>
#include <string_view>

#include "server/http/http_message.hpp"

namespace strider::server::http {

struct AuthPolicy {
  std::optional<std::string> token;
  bool loopback_without_token = false;  // --http-no-token-on-loopback
};

bool authorized(const HttpRequest& request, const AuthPolicy& policy);

// "127.0.0.1:8080", "localhost", "[::1]:80": a name that can only mean this machine.
bool is_loopback_host(std::string_view host);

// Equal contents, in time that depends only on the lengths.
bool constant_time_equal(std::string_view a, std::string_view b);

}  // namespace strider::server::http
