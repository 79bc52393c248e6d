#include "tests/client/fake_server.hpp"

#include <array>

#include <boost/asio/write.hpp>

#include "common/protocol/auth.hpp"
#include "common/protocol/message_codec.hpp"

namespace strider::client::testing {

namespace asio = boost::asio;
using asio::ip::tcp;
using boost::system::error_code;

namespace {

// Runs `io` until `done` or the timeout; on timeout cancels `cancel` and
// lets the aborted handler finish. Returns false on timeout.
template <class Cancel>
bool run_until(asio::io_context& io, const bool& done, std::chrono::milliseconds timeout, Cancel cancel) {
  io.restart();
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done && std::chrono::steady_clock::now() < end) {
    io.run_one_for(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()));
  }
  if (done) return true;
  cancel();
  io.restart();
  while (!done) io.run_one_for(1s);
  return false;
}

}  // namespace

FakeServer::FakeServer() : acceptor_(io_, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0)) {
  port_ = acceptor_.local_endpoint().port();
}

std::unique_ptr<FakePeer> FakeServer::accept(std::chrono::milliseconds timeout) {
  tcp::socket socket(io_);
  bool done = false;
  error_code result;
  acceptor_.async_accept(socket, [&](const error_code& ec) {
    result = ec;
    done = true;
  });
  if (!run_until(io_, done, timeout, [&] { acceptor_.cancel(); }) || result) return nullptr;
  return std::make_unique<FakePeer>(io_, std::move(socket));
}

FakePeer::FakePeer(asio::io_context& io, tcp::socket socket) : io_(io), socket_(std::move(socket)) {}

FakePeer::~FakePeer() { close(); }

std::optional<protocol::Message> FakePeer::read(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    // Frames already received first.
    while (!pending_.empty() && !decoder_.failed()) {
      const std::size_t used = decoder_.feed(pending_);
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(used));
      if (auto frame = decoder_.frame()) {
        auto message = protocol::decode_message(*frame);
        if (!message.ok()) {
          error_ = to_string(message.errors());
          return std::nullopt;
        }
        return std::move(message).value();
      }
    }
    if (decoder_.failed()) {
      error_ = decoder_.error()->str();
      return std::nullopt;
    }
    if (closed_) return std::nullopt;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      error_ = "timed out waiting for a message";
      return std::nullopt;
    }
    std::array<std::uint8_t, 65536> buffer{};
    bool done = false;
    error_code result;
    std::size_t got = 0;
    socket_.async_read_some(asio::buffer(buffer), [&](const error_code& ec, std::size_t n) {
      result = ec;
      got = n;
      done = true;
    });
    if (!run_until(io_, done, left, [&] { socket_.cancel(); })) {
      error_ = "timed out waiting for a message";
      return std::nullopt;
    }
    pending_.insert(pending_.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(got));
    if (result) {
      closed_ = true;
      error_ = "the client closed the connection";
    }
  }
}

void FakePeer::send(const protocol::Message& message) {
  if (closed_) return;
  std::vector<std::uint8_t> frame;
  protocol::encode_message(message, frame);
  error_code ec;
  asio::write(socket_, asio::buffer(frame), ec);
  if (ec) closed_ = true;
}

void FakePeer::close() {
  error_code ignored;
  socket_.shutdown(tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
  closed_ = true;
}

std::optional<FakePeer::Handshake> FakePeer::handshake(const std::string& token, const std::string& refuse_reason) {
  Handshake h;
  auto hello = expect<protocol::Hello>();
  if (!hello) return std::nullopt;
  h.hello = *hello;
  h.server_nonce = protocol::make_nonce().value();
  send(protocol::Challenge{protocol::kProtocolVersion, h.server_nonce});
  auto response = expect<protocol::AuthResponse>();
  if (!response) return std::nullopt;
  h.response = *response;
  h.mac_ok = protocol::verify_auth_mac(token.empty() ? std::string_view("") : std::string_view(token),
                                       h.server_nonce, response->client_nonce, hello->client_id, response->mac);
  h.accepted = refuse_reason.empty() && (token.empty() || h.mac_ok);
  if (h.accepted) {
    send(protocol::AuthResult{true, ""});
  } else {
    send(protocol::AuthResult{false, refuse_reason.empty() ? "wrong token" : refuse_reason});
    close();
  }
  return h;
}

}  // namespace strider::client::testing
