#pragma once
// The transport of every fake protocol peer in the tests (a scripted server
// for the client's tests, a scripted client for the server's): one TCP
// socket that sends and receives protocol messages through common/protocol,
// one blocking step at a time with a timeout on every wait, so a test reads
// like the conversation it checks and never hangs.
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>

#include "common/protocol/frame_decoder.hpp"
#include "common/protocol/message_codec.hpp"
#include "common/protocol/messages.hpp"

namespace strider::testing {

// Runs `io` until `done` or the timeout; on timeout calls `cancel` and lets
// the aborted handler finish. Returns false on timeout.
template <class Cancel>
bool run_until(boost::asio::io_context& io, const bool& done, std::chrono::milliseconds timeout, Cancel cancel) {
  io.restart();
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done && std::chrono::steady_clock::now() < end)
    io.run_one_for(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()));
  if (done) return true;
  cancel();
  io.restart();
  while (!done) io.run_one_for(std::chrono::seconds(1));
  return false;
}

class MessageSocket {
 public:
  // An accepted connection, or (one argument) a socket to connect().
  MessageSocket(boost::asio::io_context& io, boost::asio::ip::tcp::socket socket)
      : io_(io), socket_(std::move(socket)) {}
  explicit MessageSocket(boost::asio::io_context& io) : io_(io), socket_(io) {}
  ~MessageSocket() { close(); }
  MessageSocket(const MessageSocket&) = delete;
  MessageSocket& operator=(const MessageSocket&) = delete;

  // Connects to 127.0.0.1:port; false (and closed()) if it could not.
  bool connect(std::uint16_t port) {
    boost::system::error_code ec;
    socket_.connect({boost::asio::ip::make_address("127.0.0.1"), port}, ec);
    closed_ = static_cast<bool>(ec);
    return !ec;
  }

  // The next message; nullopt on timeout, on close (closed()) or on a bad
  // frame, with error() saying which.
  std::optional<protocol::Message> read(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      while (!pending_.empty() && !decoder_.failed()) {  // frames already received first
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
      if (!receive_some(end)) return std::nullopt;
    }
  }

  // Frames `message` as `version` (Hello always as the handshake version).
  void send(const protocol::Message& message, std::uint16_t version = protocol::kProtocolVersion) {
    std::vector<std::uint8_t> frame;
    protocol::encode_message(message, frame, version);
    send_raw(frame);
  }
  void send_raw(const std::vector<std::uint8_t>& bytes) {
    if (closed_) return;
    boost::system::error_code ec;
    boost::asio::write(socket_, boost::asio::buffer(bytes), ec);
    if (ec) closed_ = true;
  }

  // Reads and drops bytes until the peer closes (true) or the timeout.
  bool wait_for_close(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!closed_) {
      pending_.clear();
      if (!receive_some(end)) return closed_;
    }
    return true;
  }

  void close() {
    boost::system::error_code ignored;
    socket_.shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    closed_ = true;
  }
  // Accept frames of these versions from now on (after the handshake).
  void set_versions(std::uint16_t min, std::uint16_t max) { decoder_.set_versions(min, max); }
  bool closed() const { return closed_; }
  const std::string& error() const { return error_; }

 private:
  // One read into pending_ before `end`; false on timeout. A read error
  // (EOF, reset) sets closed().
  bool receive_some(std::chrono::steady_clock::time_point end) {
    std::array<std::uint8_t, 65536> buffer{};
    bool done = false;
    boost::system::error_code result;
    std::size_t got = 0;
    socket_.async_read_some(boost::asio::buffer(buffer), [&](const boost::system::error_code& ec, std::size_t n) {
      result = ec;
      got = n;
      done = true;
    });
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0 || !run_until(io_, done, left, [&] { socket_.cancel(); })) {
      error_ = "timed out waiting for a message";
      return false;
    }
    pending_.insert(pending_.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(got));
    if (result) {
      closed_ = true;
      error_ = "the peer closed the connection";
    }
    return true;
  }

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::socket socket_;
  protocol::FrameDecoder decoder_;
  std::vector<std::uint8_t> pending_;  // received, not yet fed
  bool closed_ = false;
  std::string error_;
};

}  // namespace strider::testing
