#include "server/net/session.hpp"

#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>

#include "common/protocol/message_codec.hpp"
#include "common/protocol/version_negotiation.hpp"
#include "server/net/listen_address.hpp"

namespace strider::server {
namespace {

std::string clip(std::string text) {
  if (text.size() > protocol::kMaxTextBytes) {
    text.resize(protocol::kMaxTextBytes);
    // Do not cut a UTF-8 sequence in half.
    while (!text.empty() && (static_cast<unsigned char>(text.back()) & 0xC0) == 0x80) text.pop_back();
    if (!text.empty() && (static_cast<unsigned char>(text.back()) & 0x80)) text.pop_back();
  }
  if (text.empty()) text = "error";
  return text;
}

// A diagnostic as sent on the wire: "<element> attribute '<field>': <what>"
// (the log line prefixes the peer address).
std::string wire_text(const Diagnostic& d) {
  std::string out = d.element;
  if (!d.attribute.empty()) out += (out.empty() ? "" : " ") + std::string("attribute '") + d.attribute + "'";
  if (!out.empty()) out += ": ";
  return out + d.message;
}

}  // namespace

Session::Session(boost::asio::ip::tcp::socket socket, SessionContext& context)
    : socket_(std::move(socket)), context_(context) {
  boost::system::error_code ec;
  const auto remote = socket_.remote_endpoint(ec);
  peer_ = ec ? "unknown peer" : endpoint_text(remote);
  socket_.set_option(boost::asio::ip::tcp::no_delay(true), ec);
  started_ = last_activity_ = Clock::now();
}

void Session::start() { read_more(); }

void Session::read_more() {
  if (state_ == State::closed) return;
  auto self = shared_from_this();
  socket_.async_read_some(boost::asio::buffer(input_), [self](const boost::system::error_code& ec, std::size_t n) {
    if (self->state_ == State::closed) return;
    if (self->closing_) {
      // Draining after the final frame: discard until the peer closes.
      if (ec) self->close_now(); else self->read_more();
      return;
    }
    if (ec) {
      if (auto d = self->decoder_.finish(); d && ec == boost::asio::error::eof) self->log(wire_text(*d));
      self->close_now();
      return;
    }
    self->last_activity_ = Clock::now();
    self->input_pos_ = 0;
    self->input_len_ = n;
    self->process();
  });
}

void Session::process() {
  while (input_pos_ < input_len_ && state_ != State::registering && is_open()) {
    const std::span<const std::uint8_t> bytes(input_.data() + input_pos_, input_len_ - input_pos_);
    input_pos_ += decoder_.feed(bytes);
    if (decoder_.failed()) {
      fail(protocol::ErrorCode::kProtocolError, wire_text(*decoder_.error()));
      break;
    }
    if (auto frame = decoder_.frame()) handle(*frame);
  }
  if (state_ == State::registering || state_ == State::closed) return;  // resumed by on_registered
  read_more();
}

void Session::handle(const protocol::FrameView& frame) {
  auto decoded = protocol::decode_message(frame);
  if (!decoded.ok()) {
    fail(protocol::ErrorCode::kProtocolError, wire_text(decoded.errors().front()));
    return;
  }
  protocol::Message& message = decoded.value();
  const std::string type(protocol::message_type_name(protocol::message_type(message)));
  if (auto* e = std::get_if<protocol::Error>(&message)) {
    log("client sent Error " + std::to_string(static_cast<int>(e->code)) + ": " + e->text);
    close_now();
    return;
  }
  if (std::holds_alternative<protocol::Goodbye>(message)) {
    closing_ = true;
    closing_since_ = Clock::now();
    write_more();
    return;
  }
  switch (state_) {
    case State::hello:
      if (auto* h = std::get_if<protocol::Hello>(&message)) return handle_hello(*h);
      if (std::holds_alternative<protocol::AuthResponse>(message))
        return fail(protocol::ErrorCode::kProtocolError, "AuthResponse before Hello");
      return fail(protocol::ErrorCode::kUnauthenticated, type + " before authentication");
    case State::auth:
      if (auto* a = std::get_if<protocol::AuthResponse>(&message)) return handle_auth(*a);
      if (std::holds_alternative<protocol::Hello>(message))
        return fail(protocol::ErrorCode::kProtocolError, "second Hello during the handshake");
      return fail(protocol::ErrorCode::kUnauthenticated, type + " before authentication");
    case State::registering:
    case State::closed:
      return;
    case State::ready:
      break;
  }
  auto self = shared_from_this();
  Coordinator& c = *context_.coordinator;
  if (auto* w = std::get_if<protocol::WorkRequest>(&message)) return c.on_work_request(self, *w);
  if (auto* r = std::get_if<protocol::ResultBatch>(&message)) return c.on_result_batch(self, *r);
  if (auto* h = std::get_if<protocol::Heartbeat>(&message)) return c.on_heartbeat(self, *h);
  if (auto* m = std::get_if<protocol::ModelRequest>(&message)) return c.on_model_request(self, *m);
  if (std::holds_alternative<protocol::Hello>(message) || std::holds_alternative<protocol::AuthResponse>(message))
    return fail(protocol::ErrorCode::kProtocolError, type + " after the handshake");
  fail(protocol::ErrorCode::kProtocolError, type + " is a server message; a client must not send it");
}

void Session::handle_hello(const protocol::Hello& hello) {
  hello_ = hello;
  client_name_ = hello.client_id;
  auto version = protocol::negotiate_version(hello.supported_versions, protocol::supported_versions());
  if (!version.ok()) return fail(protocol::ErrorCode::kUnsupportedVersion, version.errors().front().message);
  auto nonce = protocol::make_nonce();
  if (!nonce.ok()) return fail(protocol::ErrorCode::kInternal, "internal error: " + nonce.errors().front().message);
  version_ = version.value();
  server_nonce_ = nonce.value();
  decoder_.set_versions(version_, version_);
  state_ = State::auth;
  send(protocol::Challenge{version_, server_nonce_});
}

void Session::handle_auth(const protocol::AuthResponse& response) {
  if (context_.token &&
      !protocol::verify_auth_mac(*context_.token, server_nonce_, response.client_nonce, hello_.client_id, response.mac))
    return refuse("authentication failed: wrong token for client '" + hello_.client_id + "'");
  state_ = State::registering;
  std::weak_ptr<Session> weak = shared_from_this();
  auto executor = socket_.get_executor();
  context_.store->register_client(hello_.client_id, hello_.build_fingerprint,
                                  [weak, executor](const store::WriteResult& result) {
                                    boost::asio::post(executor, [weak, result] {
                                      if (auto self = weak.lock()) self->on_registered(result);
                                    });
                                  });
}

void Session::on_registered(const store::WriteResult& result) {
  if (state_ != State::registering) return;
  if (!result.ok()) {
    fail(protocol::ErrorCode::kInternal, "internal error: cannot register the client: " + to_string(result.errors()));
    return;
  }
  client_id_ = result.value();
  if (auto reason = context_.coordinator->flag_reason(client_id_))
    return refuse("client '" + client_name_ + "' is flagged: " + *reason);
  state_ = State::ready;
  send(protocol::AuthResult{true, ""});
  context_.coordinator->attach(shared_from_this());
  log("authenticated as client " + std::to_string(client_id_) + " '" + client_name_ + "' (" +
      std::to_string(hello_.thread_count) + " threads)");
  process();
}

void Session::refuse(const std::string& reason) {
  log("handshake refused: " + reason);
  send(protocol::AuthResult{false, clip(reason)});
  closing_ = true;
  closing_since_ = Clock::now();
  write_more();
}

void Session::fail(protocol::ErrorCode code, const std::string& text) {
  if (!is_open()) return;
  log(text);
  send(protocol::Error{code, clip(text)});
  closing_ = true;
  closing_since_ = Clock::now();
  write_more();
}

void Session::send(const protocol::Message& message) {
  if (!is_open()) return;
  protocol::encode_message(message, collecting_, version_);
  if (collecting_.size() + writing_.size() > context_.limits.max_queued_bytes) {
    log("outgoing queue over " + std::to_string(context_.limits.max_queued_bytes) +
        " bytes: the client is not reading; closing");
    close_now();
    return;
  }
  write_more();
}

void Session::write_more() {
  if (write_in_flight_ || state_ == State::closed) return;
  if (collecting_.empty()) {
    if (closing_) {
      // Everything is written: end our side, then read until the peer
      // closes, so the final frame is not lost to a reset.
      boost::system::error_code ec;
      socket_.shutdown(boost::asio::ip::tcp::socket::shutdown_send, ec);
      if (ec) close_now();
      else if (state_ == State::registering) read_more();
    }
    return;
  }
  std::swap(collecting_, writing_);
  collecting_.clear();
  write_in_flight_ = true;
  auto self = shared_from_this();
  boost::asio::async_write(socket_, boost::asio::buffer(writing_),
                           [self](const boost::system::error_code& ec, std::size_t) {
                             self->write_in_flight_ = false;
                             self->writing_.clear();
                             if (ec) {
                               self->close_now();
                               return;
                             }
                             self->write_more();
                           });
}

void Session::check_deadline(Clock::time_point now) {
  if (state_ == State::closed) return;
  if (closing_) {
    if (now - closing_since_ > std::chrono::seconds(2)) close_now();
    return;
  }
  if (state_ != State::ready && now - started_ > context_.limits.handshake_timeout) {
    fail(protocol::ErrorCode::kProtocolError,
         "handshake not completed within " + std::to_string(context_.limits.handshake_timeout.count()) + " ms");
  } else if (state_ == State::ready && now - last_activity_ > context_.limits.idle_timeout) {
    fail(protocol::ErrorCode::kProtocolError,
         "no message for " + std::to_string(context_.limits.idle_timeout.count()) + " ms");
  }
}

void Session::shut_down() {
  if (!is_open()) return;
  send(protocol::Error{protocol::ErrorCode::kShuttingDown, "server shutting down"});
  closing_ = true;
  closing_since_ = Clock::now();
  write_more();
}

void Session::close_now() {
  if (state_ == State::closed) return;
  auto self = shared_from_this();  // the registry may hold the last reference
  const bool attached = state_ == State::ready;
  state_ = State::closed;
  boost::system::error_code ec;
  socket_.close(ec);
  if (attached) context_.coordinator->detach(*this);
  if (context_.closed) context_.closed(this);
}

}  // namespace strider::server
