#include "server/http/http_server.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/http/write.hpp>
#include <array>
#include <optional>
#include <unordered_map>

#include "server/net/listen_address.hpp"

namespace strider::server::http {

namespace beast = boost::beast;
namespace bhttp = boost::beast::http;
using tcp = boost::asio::ip::tcp;

namespace {
class Connection;
}  // namespace

struct HttpServer::Shared {
  Handler handler;
  HttpLimits limits;
  LogSink log;
  // The open connections, to close them on stop(); server thread only.
  std::unordered_map<const void*, std::weak_ptr<Connection>> open;
};

namespace {

// Headers every response carries: the page loads only its own files and
// cannot be framed by another site.
void add_security_headers(bhttp::response<bhttp::string_body>& r) {
  r.set(bhttp::field::server, "strider-server");
  r.set("X-Content-Type-Options", "nosniff");
  r.set("X-Frame-Options", "DENY");
  r.set("Referrer-Policy", "no-referrer");
  r.set("Content-Security-Policy", "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'");
}

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket socket, std::shared_ptr<HttpServer::Shared> shared)
      : stream_(std::move(socket)),
        shared_(std::move(shared)),
        buffer_(shared_->limits.max_header_bytes + shared_->limits.max_body_bytes) {
    boost::system::error_code ec;
    const auto peer = stream_.socket().remote_endpoint(ec);
    peer_loopback_ = !ec && peer.address().is_loopback();
    peer_ = ec ? std::string("?") : endpoint_text(peer);
  }
  ~Connection() { shared_->open.erase(this); }

  void read_next() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(shared_->limits.max_header_bytes));
    parser_->body_limit(shared_->limits.max_body_bytes);
    stream_.expires_after(shared_->limits.read_timeout);
    bhttp::async_read(stream_, buffer_, *parser_,
                      [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  // Answers `status` with a short text and closes: for connections refused
  // before any request is read.
  void refuse(bhttp::status status, const std::string& text) {
    auto r = std::make_shared<bhttp::response<bhttp::string_body>>(status, 11);
    r->set(bhttp::field::content_type, "application/json");
    r->body() = json_error(static_cast<int>(status), text).body;
    r->keep_alive(false);
    add_security_headers(*r);
    r->prepare_payload();
    send(std::move(r), true, true);
  }

  void close();

 private:
  void on_read(beast::error_code ec) {
    if (ec == bhttp::error::end_of_stream || ec == beast::error::timeout || ec == boost::asio::error::eof ||
        ec == boost::asio::error::operation_aborted) {
      close();
      return;
    }
    if (ec && ec.category() == bhttp::make_error_code(bhttp::error::bad_method).category()) {
      // Not HTTP, or over a size limit: say so and hang up.
      if (shared_->log) shared_->log("dashboard: " + peer_ + ": bad request: " + ec.message());
      refuse(bhttp::status::bad_request, "bad request: " + ec.message());
      return;
    }
    if (ec) {
      close();
      return;
    }
    const auto& req = parser_->get();
    HttpRequest request;
    request.method = std::string(req.method_string());
    request.target = std::string(req.target());
    request.host = std::string(req[bhttp::field::host]);
    request.authorization = std::string(req[bhttp::field::authorization]);
    request.peer_loopback = peer_loopback_;
    HttpResponse answer;
    try {
      answer = shared_->handler(request);
    } catch (const std::exception& e) {
      if (shared_->log) shared_->log("dashboard: " + request.target + ": " + e.what());
      answer = json_error(500, "internal error");
    }
    auto r = std::make_shared<bhttp::response<bhttp::string_body>>(static_cast<bhttp::status>(answer.status),
                                                                    req.version());
    r->set(bhttp::field::content_type, answer.content_type);
    for (const auto& [name, value] : answer.headers) r->set(name, value);
    add_security_headers(*r);
    r->keep_alive(req.keep_alive());
    r->body() = std::move(answer.body);
    r->prepare_payload();  // Content-Length of the body, also for HEAD, whose body is then dropped
    if (req.method() == bhttp::verb::head) r->body().clear();
    const bool last = !r->keep_alive();
    send(std::move(r), last);
  }

  // `drain`: the peer may still be sending what was refused; closing with
  // unread data would reset the connection and could destroy the answer
  // before the peer reads it, so read and drop its bytes for a moment first.
  void send(std::shared_ptr<bhttp::response<bhttp::string_body>> r, bool last, bool drain = false) {
    stream_.expires_after(shared_->limits.write_timeout);
    bhttp::async_write(stream_, *r, [self = shared_from_this(), r, last, drain](beast::error_code ec, std::size_t) {
      if (!ec && drain) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        self->stream_.expires_after(std::chrono::seconds(1));
        self->discard_input();
        return;
      }
      if (ec || last) {
        self->close();
        return;
      }
      self->read_next();
    });
  }

  void discard_input() {
    stream_.async_read_some(boost::asio::buffer(discard_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) self->close();
      else self->discard_input();
    });
  }

  beast::tcp_stream stream_;
  std::shared_ptr<HttpServer::Shared> shared_;
  beast::flat_buffer buffer_;
  std::optional<bhttp::request_parser<bhttp::string_body>> parser_;
  bool peer_loopback_ = false;
  std::string peer_;
  std::array<char, 4096> discard_{};
};

void Connection::close() {
  if (!stream_.socket().is_open()) return;
  beast::error_code ec;
  stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  stream_.close();
}

}  // namespace

Result<std::unique_ptr<HttpServer>> HttpServer::start(const std::string& listen, HttpLimits limits, Handler handler,
                                                      LogSink log) {
  using R = Result<std::unique_ptr<HttpServer>>;
  auto endpoint = parse_listen_address(listen);
  if (!endpoint.ok()) return endpoint.errors();
  std::unique_ptr<HttpServer> server(new HttpServer());
  server->acceptor_ = std::make_unique<tcp::acceptor>(server->io_);
  auto& acceptor = *server->acceptor_;
  const std::string where = endpoint_text(endpoint.value());
  boost::system::error_code ec;
  auto fail = [&](const std::string& what) {
    return R::failure(Diagnostic{"--http", 0, "", "", "cannot " + what + " " + where + ": " + ec.message()});
  };
  if (acceptor.open(endpoint->protocol(), ec); ec) return fail("open a socket for");
  if (acceptor.set_option(tcp::acceptor::reuse_address(true), ec); ec) return fail("configure");
  if (acceptor.bind(endpoint.value(), ec); ec) return fail("bind");
  if (acceptor.listen(64, ec); ec) return fail("listen on");
  const auto bound = acceptor.local_endpoint(ec);
  if (ec) return fail("read the address of");
  server->listening_ = endpoint_text(bound);
  server->port_ = bound.port();
  server->shared_ = std::make_shared<Shared>();
  server->shared_->handler = std::move(handler);
  server->shared_->limits = limits;
  server->shared_->log = std::move(log);
  server->accept_more();
  HttpServer* raw = server.get();
  server->thread_ = std::thread([raw] { raw->io_.run(); });
  return server;
}

void HttpServer::accept_more() {
  acceptor_->async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec == boost::asio::error::operation_aborted || !acceptor_->is_open()) return;
    if (ec) {
      // EMFILE and the like: try again shortly rather than spin.
      auto retry = std::make_shared<boost::asio::steady_timer>(io_, std::chrono::milliseconds(100));
      retry->async_wait([this, retry](const boost::system::error_code& e) {
        if (!e && acceptor_->is_open()) accept_more();
      });
      return;
    }
    const bool full = shared_->open.size() >= shared_->limits.max_connections;
    auto connection = std::make_shared<Connection>(std::move(socket), shared_);
    shared_->open[connection.get()] = connection;
    if (full) connection->refuse(bhttp::status::service_unavailable, "too many connections");
    else connection->read_next();
    accept_more();
  });
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::stop() {
  if (!thread_.joinable()) return;
  // Closed on the server's thread; their objects go with the io_context.
  boost::asio::post(io_, [this] {
    boost::system::error_code ec;
    acceptor_->close(ec);
    for (auto& [raw, weak] : std::unordered_map<const void*, std::weak_ptr<Connection>>(shared_->open))
      if (auto c = weak.lock()) c->close();
    io_.stop();
  });
  thread_.join();
}

}  // namespace strider::server::http
