#pragma once
// What the dashboard answers to a request, apart from sockets: the page's
// static files to anyone (they hold no data and are the same as in the
// source tree), everything under /api/ only to an authorized request (401
// otherwise), GET and HEAD only.
#include <string_view>

#include "server/http/dashboard_auth.hpp"
#include "server/http/http_message.hpp"

namespace strider::server::http {

// The JSON API: `path` is what follows "/api" without the query ("/runs").
class ApiHandler {
 public:
  virtual ~ApiHandler() = default;
  virtual HttpResponse get(std::string_view path) = 0;
};

HttpResponse route(const HttpRequest& request, const AuthPolicy& policy, ApiHandler& api);

}  // namespace strider::server::http
