#pragma once
// One client connection: frame I/O with FrameDecoder, the handshake
// (Hello -> Challenge -> AuthResponse -> AuthResult, docs/protocol.md), then
// routing of work messages to the Coordinator. Reads are async_read_some
// into a reused 64 KiB buffer; writes are async with one buffer being
// written and one collecting frames (both reused), bounded: a client that
// stops reading is disconnected once max_queued_bytes are waiting.
// Every bad input is logged with the peer address, answered with Error (or
// ResultReject) and the connection closed; nothing else is affected.
#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/protocol/auth.hpp"
#include "common/protocol/frame_decoder.hpp"
#include "common/protocol/messages.hpp"
#include "server/coordinator/client_link.hpp"
#include "server/coordinator/coordinator.hpp"

namespace strider::server {

struct SessionLimits {
  std::chrono::milliseconds handshake_timeout{10000};  // Hello to AuthResult
  std::chrono::milliseconds idle_timeout{300000};      // no message at all for this long
  std::size_t max_queued_bytes = 48u << 20;            // outgoing bytes not yet written
};

// What every session shares (owned by the Server; io thread only).
struct SessionContext {
  std::shared_ptr<Coordinator> coordinator;
  store::Store* store = nullptr;
  std::optional<std::string> token;  // none: any AuthResponse is accepted (loopback only)
  SessionLimits limits;
  LogSink log;
  std::function<void(const void* session)> closed;  // removes it from the server's registry
};

class Session final : public ClientLink, public std::enable_shared_from_this<Session> {
 public:
  using Clock = std::chrono::steady_clock;
  Session(boost::asio::ip::tcp::socket socket, SessionContext& context);
  void start();

  void send(const protocol::Message& message) override;
  void fail(protocol::ErrorCode code, const std::string& text) override;
  bool is_open() const override { return state_ != State::closed && !closing_; }
  const std::string& peer() const override { return peer_; }
  std::int64_t client_id() const override { return client_id_; }
  const std::string& client_name() const override { return client_name_; }

  // Watchdog, called once a tick: closes a session past its deadline.
  void check_deadline(Clock::time_point now);
  // Server shutdown: Error(6) and close.
  void shut_down();
  // Closes at once without a goodbye.
  void close_now();

 private:
  enum class State { hello, auth, registering, ready, closed };
  void read_more();
  void process();
  void handle(const protocol::FrameView& frame);
  void handle_hello(const protocol::Hello& hello);
  void handle_auth(const protocol::AuthResponse& response);
  void on_registered(const store::WriteResult& result);
  void refuse(const std::string& reason);
  void write_more();
  void log(const std::string& text) const { if (context_.log) context_.log(peer_ + ": " + text); }

  boost::asio::ip::tcp::socket socket_;
  SessionContext& context_;
  std::string peer_;
  State state_ = State::hello;
  bool closing_ = false;  // final frame queued; close once written
  protocol::FrameDecoder decoder_;
  std::uint16_t version_ = protocol::kHandshakeVersion;
  std::array<std::uint8_t, 65536> input_{};
  std::size_t input_pos_ = 0, input_len_ = 0;
  std::vector<std::uint8_t> collecting_, writing_;
  bool write_in_flight_ = false;
  protocol::Hello hello_;
  protocol::Nonce server_nonce_{};
  std::int64_t client_id_ = 0;
  std::string client_name_;
  Clock::time_point started_, last_activity_, closing_since_;
};

}  // namespace strider::server
