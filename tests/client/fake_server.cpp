#include "tests/client/fake_server.hpp"

#include "common/protocol/auth.hpp"
#include "common/protocol/message_codec.hpp"

namespace strider::client::testing {

namespace asio = boost::asio;
using asio::ip::tcp;
using boost::system::error_code;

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
  if (!strider::testing::run_until(io_, done, timeout, [&] { acceptor_.cancel(); }) || result) return nullptr;
  return std::make_unique<FakePeer>(io_, std::move(socket));
}

std::optional<protocol::Message> FakePeer::read(std::chrono::milliseconds timeout) {
  auto message = socket_.read(timeout);
  if (!message) error_ = socket_.error();
  return message;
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
