#include "server/http/http_server.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

#include "tests/http/raw_http.hpp"

namespace strider::server::http {
namespace {

using namespace std::chrono_literals;
using testing::round_trip;
using testing::get_request;
using testing::RawConnection;

// Answers "hello TARGET", or throws for /throw.
std::unique_ptr<HttpServer> start(HttpLimits limits = {}) {
  auto s = HttpServer::start(
      "127.0.0.1:0", limits,
      [](const HttpRequest& r) {
        if (r.target == "/throw") throw std::runtime_error("boom");
        HttpResponse out;
        out.content_type = "text/plain";
        out.body = "hello " + r.target + (r.peer_loopback ? " from loopback" : "");
        return out;
      },
      {});
  EXPECT_TRUE(s.ok()) << to_string(s.errors());
  return s.ok() ? std::move(s).value() : nullptr;
}

bool status_is(const std::string& response, int status) {
  return response.rfind("HTTP/1.1 " + std::to_string(status) + " ", 0) == 0;
}

TEST(HttpServer, AnswersAndKeepsConnectionsAlive) {
  auto server = start();
  ASSERT_TRUE(server);
  const std::string r = round_trip(server->port(), get_request("/x"));
  EXPECT_TRUE(status_is(r, 200)) << r;
  EXPECT_NE(r.find("hello /x from loopback"), std::string::npos) << r;
  EXPECT_NE(r.find("X-Content-Type-Options: nosniff"), std::string::npos) << r;
  EXPECT_NE(r.find("Content-Security-Policy: default-src 'self'"), std::string::npos) << r;

  RawConnection c(server->port());
  ASSERT_TRUE(c.send("GET /a HTTP/1.1\r\nHost: h\r\n\r\n"));
  EXPECT_NE(c.read(2s, "hello /a").find("hello /a"), std::string::npos);
  ASSERT_TRUE(c.send("GET /b HTTP/1.1\r\nHost: h\r\n\r\n"));
  EXPECT_NE(c.read(2s, "hello /b").find("hello /b"), std::string::npos);
}

TEST(HttpServer, HeadHasTheLengthButNoBody) {
  auto server = start();
  ASSERT_TRUE(server);
  const std::string r = round_trip(server->port(), "HEAD /abc HTTP/1.1\r\nHost: h\r\nConnection: close\r\n\r\n");
  EXPECT_TRUE(status_is(r, 200)) << r;
  EXPECT_NE(r.find("Content-Length: 24\r\n"), std::string::npos) << r;  // "hello /abc from loopback"
  EXPECT_EQ(r.find("hello"), std::string::npos) << r;
}

TEST(HttpServer, MalformedAndOversizedRequestsGet400AndTheServerGoesOn) {
  HttpLimits limits;
  limits.max_header_bytes = 1024;
  limits.max_body_bytes = 256;
  auto server = start(limits);
  ASSERT_TRUE(server);
  const unsigned short port = server->port();
  EXPECT_TRUE(status_is(round_trip(port, "THIS IS NOT HTTP\r\n\r\n"), 400));
  EXPECT_TRUE(status_is(round_trip(port, "GET / HTTP/9\r\n\r\n"), 400));
  EXPECT_TRUE(status_is(round_trip(port, "GET / HTTP/1.1\r\nBad Header\r\n\r\n"), 400));
  EXPECT_TRUE(status_is(round_trip(port, get_request("/", "X-Big: " + std::string(4000, 'a') + "\r\n")), 400));
  EXPECT_TRUE(status_is(round_trip(port, "POST / HTTP/1.1\r\nHost: h\r\nContent-Length: 100000\r\n\r\n" +
                                           std::string(2000, 'b')),
                        400));
  EXPECT_TRUE(status_is(round_trip(port, std::string(3000, 'G')), 400));
  // Still serving.
  EXPECT_TRUE(status_is(round_trip(port, get_request("/after")), 200));
}

TEST(HttpServer, HandlerErrorsBecome500) {
  auto server = start();
  ASSERT_TRUE(server);
  EXPECT_TRUE(status_is(round_trip(server->port(), get_request("/throw")), 500));
  EXPECT_TRUE(status_is(round_trip(server->port(), get_request("/fine")), 200));
}

TEST(HttpServer, ConnectionsBeyondTheLimitGet503) {
  HttpLimits limits;
  limits.max_connections = 2;
  auto server = start(limits);
  ASSERT_TRUE(server);
  RawConnection a(server->port()), b(server->port());
  ASSERT_TRUE(a.connected() && b.connected());
  std::this_thread::sleep_for(100ms);  // both accepted
  EXPECT_TRUE(status_is(round_trip(server->port(), get_request("/")), 503));
  // Once one closes, a new one is served.
  ASSERT_TRUE(a.send(get_request("/")));
  EXPECT_TRUE(status_is(a.read(2s), 200));
  std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(status_is(round_trip(server->port(), get_request("/")), 200));
}

TEST(HttpServer, SlowRequestsTimeOut) {
  HttpLimits limits;
  limits.read_timeout = 300ms;
  auto server = start(limits);
  ASSERT_TRUE(server);
  RawConnection c(server->port());
  ASSERT_TRUE(c.send("GET / HT"));  // and nothing more
  const auto t0 = std::chrono::steady_clock::now();
  c.read(3s);
  EXPECT_TRUE(c.closed());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  EXPECT_TRUE(status_is(round_trip(server->port(), get_request("/")), 200));
}

TEST(HttpServer, StopsPromptlyWithOpenConnections) {
  auto server = start();
  ASSERT_TRUE(server);
  RawConnection idle(server->port());
  ASSERT_TRUE(idle.connected());
  const auto t0 = std::chrono::steady_clock::now();
  server->stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  idle.read(1s);
  EXPECT_TRUE(idle.closed());
}

TEST(HttpServer, RefusesABadAddress) {
  EXPECT_FALSE(HttpServer::start("nonsense", {}, [](const HttpRequest&) { return HttpResponse{}; }, {}).ok());
}

}  // namespace
}  // namespace strider::server::http
