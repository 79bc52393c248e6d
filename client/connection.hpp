#pragma once
// One TCP connection to the server (Boost.Asio, callbacks on the caller's
// io_context, single-threaded): resolve and connect with a timeout, the
// handshake of docs/protocol.md (Hello framed as version 1, Challenge,
// AuthResponse with the MAC of common/protocol/auth.hpp, AuthResult), then
// verified frames in both directions. Every frame goes through
// FrameDecoder and the protocol decoders; anything malformed or out of
// sequence is answered with Error(1) and closes the connection.
#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>

#include "client/client_options.hpp"
#include "common/protocol/frame_decoder.hpp"
#include "common/protocol/messages.hpp"

namespace strider::client {

enum class CloseKind {
  kConnectFailed,   // resolve or TCP connect failed or timed out
  kHandshakeFailed, // the handshake broke off (timeout, lost, bad version)
  kRefused,         // AuthResult(refused): final
  kLost,            // the server closed the stream or the socket failed
  kProtocolError,   // a bad frame or message from the server
  kServerError,     // the server sent Error
  kServerGoodbye,   // the server sent Goodbye
};

struct CloseReason {
  CloseKind kind = CloseKind::kLost;
  std::string text;  // for the operator
};

struct HandshakeParams {
  std::string client_id;
  std::string token;  // empty: MAC under the empty key (a server without token accepts any)
  std::uint32_t threads = 1;
  std::string build_fingerprint;
  std::chrono::milliseconds connect_timeout{10000};
  std::chrono::milliseconds handshake_timeout{10000};
};

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  struct Handlers {
    std::function<void(std::uint16_t version)> on_ready;  // authenticated
    std::function<void(protocol::Message&&)> on_message;  // after on_ready; Error too
    std::function<void(const CloseReason&)> on_closed;    // once, unless the owner closed it
  };

  // Starts resolving and connecting; handlers are called on `io`'s thread.
  static std::shared_ptr<Connection> start(boost::asio::io_context& io, Endpoint server,
                                           HandshakeParams params, Handlers handlers);

  // Queues a message, framed with the negotiated version. Ignored unless
  // ready and not closing.
  void send(const protocol::Message& message);
  // Sends Goodbye after everything queued, half-closes, drains until the
  // server closes or `timeout`, then calls `done`. No handler is called
  // after this.
  void close_gracefully(std::chrono::milliseconds timeout, std::function<void()> done);
  // Closes at once; no handler is called after this.
  void abort();

  bool ready() const { return state_ == State::kReady; }
  const Endpoint& server() const { return server_; }
  std::uint16_t version() const { return version_; }

  Connection(boost::asio::io_context& io, Endpoint server, HandshakeParams params, Handlers handlers);

 private:
  enum class State { kResolving, kConnecting, kHelloSent, kAuthSent, kReady, kDraining, kClosed };

  void begin();
  void on_connected();
  void read_more();
  void on_bytes(std::size_t n);
  // Returns false when the connection closed while handling it.
  bool on_frame(const protocol::FrameView& frame);
  void on_handshake_message(protocol::Message& message);
  void write_next();
  void queue_frame(std::vector<std::uint8_t> frame);
  // Sends Error(1, text) (best effort) and closes with kProtocolError.
  void protocol_failure(const std::string& text);
  void close(CloseKind kind, std::string text, bool notify = true);
  void finish_drain();
  void arm_timer(std::chrono::milliseconds after, std::function<void()> on_expiry);

  boost::asio::io_context& io_;
  Endpoint server_;
  HandshakeParams params_;
  Handlers handlers_;
  boost::asio::ip::tcp::resolver resolver_;
  boost::asio::ip::tcp::socket socket_;
  boost::asio::steady_timer timer_;
  State state_ = State::kResolving;
  std::uint16_t version_ = protocol::kHandshakeVersion;
  protocol::FrameDecoder decoder_;
  protocol::Nonce client_nonce_{};
  std::array<std::uint8_t, 64 * 1024> read_buffer_{};
  std::deque<std::vector<std::uint8_t>> out_;
  bool writing_ = false;
  bool shutdown_after_write_ = false;
  bool silent_ = false;  // the owner closed it: no more handler calls
  std::function<void()> drained_;
};

}  // namespace strider::client
