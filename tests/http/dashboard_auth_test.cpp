#include "server/http/dashboard_auth.hpp"

#include <gtest/gtest.h>

#include "server/http/dashboard.hpp"

namespace strider::server::http {
namespace {

const std::string kToken = "0123456789abcdef-token";

HttpRequest request(std::string authorization, bool loopback = true, std::string host = "127.0.0.1:8080") {
  HttpRequest r;
  r.method = "GET";
  r.target = "/api/runs";
  r.authorization = std::move(authorization);
  r.peer_loopback = loopback;
  r.host = std::move(host);
  return r;
}

TEST(DashboardAuth, BearerTokenMustMatchExactly) {
  const AuthPolicy policy{kToken, false};
  EXPECT_TRUE(authorized(request("Bearer " + kToken), policy));
  EXPECT_TRUE(authorized(request("bearer " + kToken), policy));  // the scheme is case-insensitive
  EXPECT_FALSE(authorized(request(""), policy));
  EXPECT_FALSE(authorized(request("Bearer "), policy));
  EXPECT_FALSE(authorized(request("Bearer " + kToken + "x"), policy));
  EXPECT_FALSE(authorized(request("Bearer " + kToken.substr(1)), policy));
  EXPECT_FALSE(authorized(request("Basic " + kToken), policy));
  EXPECT_FALSE(authorized(request(kToken), policy));
}

TEST(DashboardAuth, LoopbackWithoutTokenOnlyWhenAllowedAndHostIsLoopback) {
  EXPECT_FALSE(authorized(request(""), AuthPolicy{kToken, false}));
  EXPECT_FALSE(authorized(request(""), AuthPolicy{std::nullopt, false}));
  const AuthPolicy open{std::nullopt, true};
  EXPECT_TRUE(authorized(request(""), open));
  EXPECT_TRUE(authorized(request("", true, "localhost:9000"), open));
  EXPECT_TRUE(authorized(request("", true, "[::1]:9000"), open));
  // A remote peer, or a page that reached loopback under another name (DNS rebinding).
  EXPECT_FALSE(authorized(request("", false), open));
  EXPECT_FALSE(authorized(request("", true, "evil.example:8080"), open));
  EXPECT_FALSE(authorized(request("", true, ""), open));
  // With a token as well, remote peers still need it.
  const AuthPolicy both{kToken, true};
  EXPECT_FALSE(authorized(request("", false), both));
  EXPECT_TRUE(authorized(request("Bearer " + kToken, false), both));
}

TEST(DashboardAuth, LoopbackHostNames) {
  EXPECT_TRUE(is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("127.1.2.3:80"));
  EXPECT_TRUE(is_loopback_host("LOCALHOST"));
  EXPECT_TRUE(is_loopback_host("[::1]"));
  EXPECT_FALSE(is_loopback_host("10.0.0.1:80"));
  EXPECT_FALSE(is_loopback_host("localhost.example.com"));
  EXPECT_FALSE(is_loopback_host("[::1"));
  EXPECT_FALSE(is_loopback_host("::1"));  // unbracketed IPv6 is not a valid Host
}

TEST(DashboardAuth, ConstantTimeEqual) {
  EXPECT_TRUE(constant_time_equal("abc", "abc"));
  EXPECT_FALSE(constant_time_equal("abc", "abd"));
  EXPECT_FALSE(constant_time_equal("abc", "abcd"));
  EXPECT_TRUE(constant_time_equal("", ""));
}

TEST(DashboardOptions, RefusesOpenOrUnreachableSetUps) {
  DashboardOptions o;
  o.listen = "127.0.0.1:0";
  EXPECT_FALSE(check_dashboard_options(o).ok()) << "no token and no loopback flag";
  o.auth.loopback_without_token = true;
  EXPECT_TRUE(check_dashboard_options(o).ok());
  o.listen = "0.0.0.0:8080";
  const auto refused = check_dashboard_options(o);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(to_string(refused.errors()).find("without a token"), std::string::npos) << to_string(refused.errors());
  o.auth.token = kToken;
  EXPECT_TRUE(check_dashboard_options(o).ok());
  o.listen = "not an address";
  EXPECT_FALSE(check_dashboard_options(o).ok());
}

}  // namespace
}  // namespace strider::server::http
