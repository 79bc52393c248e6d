#pragma once
// The parts of an HTTP exchange the dashboard looks at, apart from Beast:
// the router and the API are plain functions of these, testable without a
// socket.
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <utility>
#include <vector>

namespace strider::server::http {

struct HttpRequest {
  std::string method;         // "GET"
  std::string target;         // "/api/runs?x=1"
  std::string host;           // Host header
  std::string authorization;  // Authorization header
  bool peer_loopback = false; // the TCP peer is 127.0.0.0/8 or ::1
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // beyond type, length, security defaults
};

// {"error": TEXT} with the given status.
HttpResponse json_error(int status, const std::string& text);
// A 200 response with `value` as compact JSON (invalid UTF-8, e.g. in a run
// name, replaced rather than thrown on).
HttpResponse json_ok(const nlohmann::json& value);

}  // namespace strider::server::http
