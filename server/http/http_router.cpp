#include "server/http/http_router.hpp"

#include <nlohmann/json.hpp>

#include "server/http/static_assets.hpp"

namespace strider::server::http {

HttpResponse json_ok(const nlohmann::json& value) {
  HttpResponse r;
  r.body = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

HttpResponse json_error(int status, const std::string& text) {
  HttpResponse r = json_ok(nlohmann::json{{"error", text}});
  r.status = status;
  return r;
}

HttpResponse route(const HttpRequest& request, const AuthPolicy& policy, ApiHandler& api) {
  if (request.method != "GET" && request.method != "HEAD") {
    HttpResponse r = json_error(405, "only GET and HEAD are served");
    r.headers.emplace_back("Allow", "GET, HEAD");
    return r;
  }
  std::string_view path = request.target;
  if (path.empty() || path.front() != '/') return json_error(400, "the request target must be a path");
  if (const auto q = path.find_first_of("?#"); q != std::string_view::npos) path = path.substr(0, q);

  constexpr std::string_view kApi = "/api";
  if (path.substr(0, kApi.size()) == kApi && (path.size() == kApi.size() || path[kApi.size()] == '/')) {
    if (!authorized(request, policy)) {
      HttpResponse r = json_error(401, "this needs the cluster token: Authorization: Bearer TOKEN");
      r.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"strider\"");
      return r;
    }
    HttpResponse r = api.get(path.substr(kApi.size()));
    r.headers.emplace_back("Cache-Control", "no-store");
    return r;
  }
  if (const StaticAsset* asset = find_static_asset(path)) {
    HttpResponse r;
    r.content_type = std::string(asset->content_type);
    r.body = std::string(asset->body);
    r.headers.emplace_back("Cache-Control", "no-cache");
    return r;
  }
  return json_error(404, "no such page: " + std::string(path));
}

}  // namespace strider::server::http
