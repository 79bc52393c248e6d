#pragma once
// A scripted stand-in for strider-server, for client tests: listens on
// 127.0.0.1 port 0 and speaks the protocol through common/protocol, one
// blocking step at a time with a timeout on every wait, so a test reads like
// the conversation it checks and never hangs.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include "common/protocol/messages.hpp"
#include "tests/support/message_socket.hpp"

namespace strider::client::testing {

using namespace std::chrono_literals;

class FakePeer {
 public:
  FakePeer(boost::asio::io_context& io, boost::asio::ip::tcp::socket socket) : socket_(io, std::move(socket)) {}

  // The next message from the client; nullopt on timeout, on close (see
  // closed()) or on a bad frame (see error()).
  std::optional<protocol::Message> read(std::chrono::milliseconds timeout = 10s);
  // The next message, which must be an M (else nullopt and error() says what came).
  template <class M>
  std::optional<M> expect(std::chrono::milliseconds timeout = 10s) {
    auto m = read(timeout);
    if (!m) return std::nullopt;
    if (auto* v = std::get_if<M>(&*m)) return std::move(*v);
    error_ = "expected " + std::string(protocol::message_type_name(M::kType)) + ", got " +
             std::string(protocol::message_type_name(protocol::message_type(*m)));
    return std::nullopt;
  }
  // Reads until an M arrives, skipping Heartbeats (counted in heartbeats()).
  template <class M>
  std::optional<M> expect_skipping_heartbeats(std::chrono::milliseconds timeout = 10s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      auto m = read(left);
      if (!m) return std::nullopt;
      if (auto* h = std::get_if<protocol::Heartbeat>(&*m)) {
        heartbeats_.push_back(*h);
        continue;
      }
      if (auto* v = std::get_if<M>(&*m)) return std::move(*v);
      error_ = "expected " + std::string(protocol::message_type_name(M::kType)) + ", got " +
               std::string(protocol::message_type_name(protocol::message_type(*m)));
      return std::nullopt;
    }
  }
  void send(const protocol::Message& message) { socket_.send(message); }
  void close() { socket_.close(); }
  // True once the client closed its side.
  bool closed() const { return socket_.closed(); }
  const std::string& error() const { return error_; }
  const std::vector<protocol::Heartbeat>& heartbeats() const { return heartbeats_; }

  // Server side of the handshake: reads Hello, sends Challenge, reads
  // AuthResponse, answers AuthResult(ok) if `token` is empty or the MAC
  // verifies under it (and `refuse_reason` is empty), else
  // AuthResult(refused, reason). Returns the Hello, or nullopt.
  struct Handshake {
    protocol::Hello hello;
    protocol::Nonce server_nonce{};
    protocol::AuthResponse response;
    bool mac_ok = false;
    bool accepted = false;
  };
  std::optional<Handshake> handshake(const std::string& token = "", const std::string& refuse_reason = "");

 private:
  strider::testing::MessageSocket socket_;
  std::string error_;
  std::vector<protocol::Heartbeat> heartbeats_;
};

class FakeServer {
 public:
  FakeServer();  // listens on 127.0.0.1, port 0
  std::uint16_t port() const { return port_; }
  // Waits for the client to connect.
  std::unique_ptr<FakePeer> accept(std::chrono::milliseconds timeout = 10s);

 private:
  boost::asio::io_context io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::uint16_t port_ = 0;
};

}  // namespace strider::client::testing
