#include "client/connection.hpp"

#include <algorithm>

#include <boost/asio/connect.hpp>
#include <boost/asio/write.hpp>

#include "common/protocol/auth.hpp"
#include "common/protocol/message_codec.hpp"
#include "common/protocol/version_negotiation.hpp"

namespace strider::client {

namespace asio = boost::asio;
using asio::ip::tcp;
using boost::system::error_code;

namespace {

std::string seconds_text(std::chrono::milliseconds ms) {
  const double s = static_cast<double>(ms.count()) / 1000.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

}  // namespace

std::shared_ptr<Connection> Connection::start(asio::io_context& io, Endpoint server, HandshakeParams params,
                                              Handlers handlers) {
  auto c = std::make_shared<Connection>(io, std::move(server), std::move(params), std::move(handlers));
  c->begin();
  return c;
}

Connection::Connection(asio::io_context& io, Endpoint server, HandshakeParams params, Handlers handlers)
    : io_(io),
      server_(std::move(server)),
      params_(std::move(params)),
      handlers_(std::move(handlers)),
      resolver_(io),
      socket_(io),
      timer_(io) {}

void Connection::arm_timer(std::chrono::milliseconds after, std::function<void()> on_expiry) {
  timer_.expires_after(after);
  timer_.async_wait([self = shared_from_this(), on_expiry = std::move(on_expiry),
                     expiry = timer_.expiry()](const error_code& ec) {
    // A timer re-armed or cancelled since this wait began is not this one.
    if (ec || self->state_ == State::kClosed || self->timer_.expiry() != expiry) return;
    on_expiry();
  });
}

void Connection::begin() {
  state_ = State::kResolving;
  arm_timer(params_.connect_timeout, [this] {
    close(CloseKind::kConnectFailed, "no connection within " + seconds_text(params_.connect_timeout));
  });
  resolver_.async_resolve(
      server_.host, server_.port,
      [self = shared_from_this()](const error_code& ec, const tcp::resolver::results_type& results) {
        if (self->state_ != State::kResolving) return;
        if (ec) {
          self->close(CloseKind::kConnectFailed, "cannot resolve '" + self->server_.host + "': " + ec.message());
          return;
        }
        self->state_ = State::kConnecting;
        asio::async_connect(self->socket_, results, [self](const error_code& ec2, const tcp::endpoint&) {
          if (self->state_ != State::kConnecting) return;
          if (ec2) {
            self->close(CloseKind::kConnectFailed, ec2.message());
            return;
          }
          self->on_connected();
        });
      });
}

void Connection::on_connected() {
  error_code ignored;
  socket_.set_option(tcp::no_delay(true), ignored);     // small request/response frames
  socket_.set_option(asio::socket_base::keep_alive(true), ignored);  // notice a dead peer eventually
  arm_timer(params_.handshake_timeout, [this] {
    close(CloseKind::kHandshakeFailed, "no handshake within " + seconds_text(params_.handshake_timeout));
  });
  protocol::Hello hello;
  const auto versions = protocol::supported_versions();
  hello.supported_versions.assign(versions.begin(), versions.end());
  hello.client_id = params_.client_id;
  hello.thread_count = params_.threads;
  hello.build_fingerprint = params_.build_fingerprint;
  std::vector<std::uint8_t> frame;
  protocol::encode_frame(hello, frame);  // always framed as kHandshakeVersion
  state_ = State::kHelloSent;
  queue_frame(std::move(frame));
  read_more();
}

void Connection::read_more() {
  socket_.async_read_some(asio::buffer(read_buffer_), [self = shared_from_this()](const error_code& ec, std::size_t n) {
    if (self->state_ == State::kClosed) return;
    if (self->state_ == State::kDraining) {
      // Discard what arrives until the server closes (its FIN) or the timer.
      if (ec) self->finish_drain(); else self->read_more();
      return;
    }
    if (n > 0) self->on_bytes(n);
    if (self->state_ == State::kClosed) return;
    if (self->state_ == State::kDraining) {
      if (ec) self->finish_drain(); else self->read_more();
      return;
    }
    if (ec) {
      const bool handshake = self->state_ != State::kReady;
      std::string text = ec == asio::error::eof ? "the server closed the connection" : ec.message();
      if (auto end = self->decoder_.finish()) text += " (" + end->str() + ")";
      self->close(handshake ? CloseKind::kHandshakeFailed : CloseKind::kLost,
                  handshake ? text + " during the handshake" : text);
      return;
    }
    self->read_more();
  });
}

void Connection::on_bytes(std::size_t n) {
  std::span<const std::uint8_t> input(read_buffer_.data(), n);
  while (!input.empty() && state_ != State::kClosed && state_ != State::kDraining) {
    input = input.subspan(decoder_.feed(input));
    if (decoder_.failed()) {
      Diagnostic d = *decoder_.error();
      d.file = "server " + server_.str();
      protocol_failure(d.str());
      return;
    }
    if (auto frame = decoder_.frame())
      if (!on_frame(*frame)) return;
  }
}

bool Connection::on_frame(const protocol::FrameView& frame) {
  auto decoded = protocol::decode_message(frame);
  if (!decoded.ok()) {
    Diagnostic d = decoded.errors().front();
    d.file = "server " + server_.str();
    protocol_failure(d.str());
    return false;
  }
  protocol::Message message = std::move(decoded).value();
  if (state_ != State::kReady) {
    on_handshake_message(message);
    return state_ != State::kClosed;
  }
  using protocol::MessageType;
  switch (protocol::message_type(message)) {
    case MessageType::kWorkLease:
    case MessageType::kNoWork:
    case MessageType::kResultAck:
    case MessageType::kResultReject:
    case MessageType::kModelData:
      if (!silent_ && handlers_.on_message) handlers_.on_message(std::move(message));
      return state_ == State::kReady;
    case MessageType::kError: {
      const protocol::Error e = std::get<protocol::Error>(message);
      if (!silent_ && handlers_.on_message) handlers_.on_message(std::move(message));
      if (state_ != State::kReady) return false;
      close(CloseKind::kServerError,
            "server error " + std::to_string(static_cast<int>(e.code)) + ": " + e.text);
      return false;
    }
    case MessageType::kGoodbye:
      close(CloseKind::kServerGoodbye, "the server said goodbye");
      return false;
    default:
      protocol_failure("server " + server_.str() + ": unexpected " +
                       std::string(protocol::message_type_name(protocol::message_type(message))) +
                       " from the server");
      return false;
  }
}

void Connection::on_handshake_message(protocol::Message& message) {
  if (const auto* e = std::get_if<protocol::Error>(&message)) {
    close(CloseKind::kHandshakeFailed,
          "server error " + std::to_string(static_cast<int>(e->code)) + " during the handshake: " + e->text);
    return;
  }
  if (state_ == State::kHelloSent) {
    const auto* c = std::get_if<protocol::Challenge>(&message);
    if (c == nullptr) {
      protocol_failure("server " + server_.str() + ": expected Challenge, got " +
                       std::string(protocol::message_type_name(protocol::message_type(message))));
      return;
    }
    const auto versions = protocol::supported_versions();
    if (std::find(versions.begin(), versions.end(), c->protocol_version) == versions.end()) {
      const std::string text = "server " + server_.str() + ": Challenge attribute 'protocol_version': version " +
                               std::to_string(c->protocol_version) + " is not one this client speaks";
      std::vector<std::uint8_t> frame;
      protocol::encode_frame(protocol::Error{protocol::ErrorCode::kUnsupportedVersion, text}, frame);
      queue_frame(std::move(frame));
      close(CloseKind::kHandshakeFailed, text);
      return;
    }
    auto nonce = protocol::make_nonce();
    if (!nonce.ok()) {
      close(CloseKind::kHandshakeFailed, nonce.errors().front().str());
      return;
    }
    client_nonce_ = nonce.value();
    version_ = c->protocol_version;
    decoder_.set_versions(version_, version_);
    protocol::AuthResponse response;
    response.client_nonce = client_nonce_;
    response.mac = protocol::compute_auth_mac(params_.token, c->server_nonce, client_nonce_, params_.client_id);
    std::vector<std::uint8_t> frame;
    protocol::encode_frame(response, frame, version_);
    state_ = State::kAuthSent;
    queue_frame(std::move(frame));
    return;
  }
  const auto* r = std::get_if<protocol::AuthResult>(&message);
  if (r == nullptr) {
    protocol_failure("server " + server_.str() + ": expected AuthResult, got " +
                     std::string(protocol::message_type_name(protocol::message_type(message))));
    return;
  }
  if (!r->ok) {
    close(CloseKind::kRefused, r->reason);
    return;
  }
  state_ = State::kReady;
  timer_.cancel();
  if (!silent_ && handlers_.on_ready) handlers_.on_ready(version_);
}

void Connection::send(const protocol::Message& message) {
  if (state_ != State::kReady) return;
  std::vector<std::uint8_t> frame;
  protocol::encode_message(message, frame, version_);
  queue_frame(std::move(frame));
}

void Connection::queue_frame(std::vector<std::uint8_t> frame) {
  out_.push_back(std::move(frame));
  if (!writing_) write_next();
}

void Connection::write_next() {
  if (out_.empty()) {
    writing_ = false;
    if (shutdown_after_write_) {
      shutdown_after_write_ = false;
      error_code ignored;
      socket_.shutdown(tcp::socket::shutdown_send, ignored);
      if (state_ == State::kClosed) socket_.close(ignored);
    }
    return;
  }
  writing_ = true;
  asio::async_write(socket_, asio::buffer(out_.front()), [self = shared_from_this()](const error_code& ec, std::size_t) {
    if (!self->out_.empty()) self->out_.pop_front();
    if (ec) {
      self->writing_ = false;
      self->out_.clear();
      if (self->state_ == State::kDraining) {
        self->finish_drain();
      } else if (self->state_ != State::kClosed) {
        self->close(self->state_ == State::kReady ? CloseKind::kLost : CloseKind::kHandshakeFailed,
                    "cannot send to the server: " + ec.message());
      } else {
        error_code ignored;
        self->socket_.close(ignored);
      }
      return;
    }
    self->write_next();
  });
}

void Connection::protocol_failure(const std::string& text) {
  // Tell the server why (best effort; the stream cannot be resynchronised).
  std::vector<std::uint8_t> frame;
  protocol::encode_frame(protocol::Error{protocol::ErrorCode::kProtocolError, text.substr(0, protocol::kMaxTextBytes)},
                         frame, version_);
  queue_frame(std::move(frame));
  close(CloseKind::kProtocolError, text);
}

void Connection::close(CloseKind kind, std::string text, bool notify) {
  if (state_ == State::kClosed) return;
  state_ = State::kClosed;
  timer_.cancel();
  resolver_.cancel();
  error_code ignored;
  if (writing_) {
    // Let a queued Error frame go out: stop reading now, close the socket
    // when the write completes, or after a short grace period.
    shutdown_after_write_ = true;
    socket_.shutdown(tcp::socket::shutdown_receive, ignored);
    timer_.expires_after(std::chrono::seconds(2));
    timer_.async_wait([self = shared_from_this()](const error_code& ec) {
      if (ec) return;
      error_code e;
      self->socket_.close(e);
    });
  } else {
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
  }
  const bool call = notify && !silent_;
  silent_ = true;
  if (call && handlers_.on_closed) handlers_.on_closed(CloseReason{kind, std::move(text)});
}

void Connection::abort() {
  silent_ = true;
  close(CloseKind::kLost, "closed by the client", false);
  error_code ignored;
  socket_.close(ignored);
}

void Connection::close_gracefully(std::chrono::milliseconds timeout, std::function<void()> done) {
  if (state_ != State::kReady) {
    abort();
    if (done) asio::post(io_, std::move(done));
    return;
  }
  silent_ = true;
  drained_ = std::move(done);
  std::vector<std::uint8_t> frame;
  protocol::encode_frame(protocol::Goodbye{}, frame, version_);
  state_ = State::kDraining;
  timer_.expires_after(timeout);
  timer_.async_wait([self = shared_from_this()](const error_code& ec) {
    if (!ec) self->finish_drain();
  });
  // After Goodbye: half-close (our FIN), then read until the server's FIN,
  // so nothing we sent is lost to a reset by closing with unread input.
  shutdown_after_write_ = true;
  queue_frame(std::move(frame));
}

void Connection::finish_drain() {
  if (state_ != State::kDraining) return;
  state_ = State::kClosed;
  timer_.cancel();
  error_code ignored;
  socket_.close(ignored);
  if (drained_) {
    auto done = std::move(drained_);
    drained_ = nullptr;
    done();
  }
}

}  // namespace strider::client
