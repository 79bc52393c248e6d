#include "server/http/http_router.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace strider::server::http {
namespace {

const std::string kToken = "0123456789abcdef-token";

// Records the API paths it is asked for.
class FakeApi : public ApiHandler {
 public:
  HttpResponse get(std::string_view path) override {
    paths.emplace_back(path);
    HttpResponse r;
    r.body = "{\"path\":\"" + std::string(path) + "\"}";
    return r;
  }
  std::vector<std::string> paths;
};

HttpRequest get(std::string target, std::string authorization = "") {
  HttpRequest r;
  r.method = "GET";
  r.target = std::move(target);
  r.host = "127.0.0.1:1";
  r.authorization = std::move(authorization);
  r.peer_loopback = true;
  return r;
}

std::string header(const HttpResponse& r, const std::string& name) {
  for (const auto& [k, v] : r.headers)
    if (k == name) return v;
  return "";
}

TEST(HttpRouter, ServesThePageToAnyoneAndTheApiOnlyWithTheToken) {
  FakeApi api;
  const AuthPolicy policy{kToken, false};
  for (const char* page : {"/", "/index.html", "/dashboard.js", "/dashboard.css"}) {
    const auto r = route(get(page), policy, api);
    EXPECT_EQ(r.status, 200) << page;
    EXPECT_FALSE(r.body.empty()) << page;
  }
  EXPECT_NE(route(get("/"), policy, api).content_type.find("text/html"), std::string::npos);
  EXPECT_NE(route(get("/dashboard.js"), policy, api).content_type.find("javascript"), std::string::npos);
  // The page refers to its own files only (no CDN): nothing starting http(s)://.
  const std::string html = route(get("/"), policy, api).body;
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_NE(html.find("gait-canvas"), std::string::npos);

  const auto denied = route(get("/api/runs"), policy, api);
  EXPECT_EQ(denied.status, 401);
  EXPECT_NE(header(denied, "WWW-Authenticate").find("Bearer"), std::string::npos);
  EXPECT_EQ(route(get("/api/runs", "Bearer wrong-token-wrong-token"), policy, api).status, 401);
  EXPECT_EQ(route(get("/api", ""), policy, api).status, 401);
  EXPECT_TRUE(api.paths.empty()) << "the API was reached without the token";

  const auto allowed = route(get("/api/runs?since=3", "Bearer " + kToken), policy, api);
  EXPECT_EQ(allowed.status, 200);
  EXPECT_EQ(header(allowed, "Cache-Control"), "no-store");
  ASSERT_EQ(api.paths.size(), 1u);
  EXPECT_EQ(api.paths[0], "/runs");  // the query is not part of the path
}

TEST(HttpRouter, UnknownPathsMethodsAndTargets) {
  FakeApi api;
  const AuthPolicy policy{kToken, false};
  EXPECT_EQ(route(get("/nope"), policy, api).status, 404);
  EXPECT_EQ(route(get("/apix"), policy, api).status, 404);  // not under /api/
  EXPECT_EQ(route(get("http://example.com/"), policy, api).status, 400);
  EXPECT_EQ(route(get(""), policy, api).status, 400);
  HttpRequest post = get("/api/runs", "Bearer " + kToken);
  post.method = "POST";
  const auto r = route(post, policy, api);
  EXPECT_EQ(r.status, 405);
  EXPECT_EQ(header(r, "Allow"), "GET, HEAD");
  HttpRequest head = get("/");
  head.method = "HEAD";
  EXPECT_EQ(route(head, policy, api).status, 200);
  EXPECT_TRUE(api.paths.empty());
}

TEST(HttpRouter, ErrorsAreJsonEvenWithInvalidUtf8) {
  FakeApi api;
  const auto r = route(get("/\xff\xfe"), AuthPolicy{kToken, false}, api);
  EXPECT_EQ(r.status, 404);
  EXPECT_EQ(r.content_type, "application/json");
  EXPECT_EQ(r.body.rfind("{\"error\":", 0), 0u) << r.body;
}

}  // namespace
}  // namespace strider::server::http
