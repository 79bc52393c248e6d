#pragma once
// A small HTTP/1.1 server (Boost.Beast) on its own io_context and thread,
// so that a slow or hostile browser can never stall the coordinator's io
// thread. Every request is bounded: header and body sizes (over the limit,
// or not HTTP at all: 400 and the connection closed), time to read a
// request and to write a response, and the number of open connections
// (beyond it: 503 and closed). The handler runs on the server's thread.
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "common/core/result.hpp"
#include "server/coordinator/client_link.hpp"
#include "server/http/http_message.hpp"

namespace strider::server::http {

struct HttpLimits {
  std::size_t max_header_bytes = 8 * 1024;
  std::size_t max_body_bytes = 8 * 1024;  // the API reads no bodies
  std::size_t max_connections = 32;
  std::chrono::milliseconds read_timeout{10000};   // a whole request, keep-alive wait included
  std::chrono::milliseconds write_timeout{10000};  // a whole response
};

using Handler = std::function<HttpResponse(const HttpRequest&)>;

class HttpServer {
 public:
  // Binds `listen` ("127.0.0.1:8080", port 0: any free port) and starts
  // serving on a new thread.
  static Result<std::unique_ptr<HttpServer>> start(const std::string& listen, HttpLimits limits, Handler handler,
                                                   LogSink log);
  ~HttpServer();  // stop()
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  const std::string& listening() const { return listening_; }
  unsigned short port() const { return port_; }
  // Closes every connection and joins the thread. Idempotent.
  void stop();

  struct Shared;  // what the connections share: handler, limits, log, count

 private:
  HttpServer() = default;
  void accept_more();

  boost::asio::io_context io_;
  std::unique_ptr<boost::asio::ip::tcp::acceptor> acceptor_;
  std::shared_ptr<Shared> shared_;
  std::string listening_;
  unsigned short port_ = 0;
  std::thread thread_;
};

}  // namespace strider::server::http
