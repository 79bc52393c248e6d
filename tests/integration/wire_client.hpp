#pragma once
// A scripted protocol peer over a plain blocking TCP socket, for talking to
// a running strider-server process byte by byte (bad input, durability
// checks). Every connect and read has a timeout, so no test can hang.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/protocol/auth.hpp"
#include "common/protocol/frame_decoder.hpp"
#include "common/protocol/message_codec.hpp"
#include "tests/support/socket_io.hpp"

namespace strider::integration {

class WireClient {
 public:
  explicit WireClient(unsigned short port, const std::string& host = "127.0.0.1",
                      std::chrono::milliseconds timeout = std::chrono::milliseconds(5000))
      : timeout_(timeout) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return;
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    ::inet_pton(AF_INET, host.c_str(), &addr.sin_addr);
    timeval tv{static_cast<time_t>(timeout.count() / 1000), static_cast<suseconds_t>((timeout.count() % 1000) * 1000)};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    ::setsockopt(fd_, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    connected_ = ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~WireClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  WireClient(const WireClient&) = delete;
  WireClient& operator=(const WireClient&) = delete;

  bool connected() const { return connected_; }
  // This end's port (the server logs the peer as 127.0.0.1:PORT).
  unsigned short local_port() const {
    sockaddr_in addr{};
    socklen_t len = sizeof addr;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return 0;
    return ntohs(addr.sin_port);
  }
  std::uint16_t version = protocol::kHandshakeVersion;

  bool send_raw(std::span<const std::uint8_t> bytes) { return strider::testing::send_all(fd_, bytes.data(), bytes.size()); }
  bool send_raw(const std::string& bytes) {
    return send_raw(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  }
  template <class M>
  bool send(const M& m) {
    std::vector<std::uint8_t> out;
    protocol::encode_frame(m, out, version);
    return send_raw(out);
  }

  // The next message; nothing on timeout, close or an undecodable frame.
  std::optional<protocol::Message> receive() {
    for (;;) {
      while (pos_ < buffer_.size()) {
        pos_ += decoder_.feed(std::span(buffer_.data() + pos_, buffer_.size() - pos_));
        if (decoder_.failed()) return std::nullopt;
        if (auto f = decoder_.frame()) {
          auto m = protocol::decode_message(*f);
          if (!m.ok()) return std::nullopt;
          return std::move(m).value();
        }
      }
      buffer_.resize(65536);
      pos_ = 0;
      const ssize_t n = ::recv(fd_, buffer_.data(), buffer_.size(), 0);
      if (n <= 0) {
        buffer_.clear();
        return std::nullopt;
      }
      buffer_.resize(static_cast<std::size_t>(n));
    }
  }
  // Skips Heartbeat-free noise: returns the first message of type M, or
  // nothing (and `last` describes what came instead).
  template <class M>
  std::optional<M> receive_as() {
    auto m = receive();
    if (m && std::holds_alternative<M>(*m)) return std::get<M>(*m);
    last = m ? std::string(protocol::message_type_name(protocol::message_type(*m))) : "nothing";
    if (m && std::holds_alternative<protocol::Error>(*m)) last += ": " + std::get<protocol::Error>(*m).text;
    if (m && std::holds_alternative<protocol::ResultReject>(*m))
      last += ": " + std::get<protocol::ResultReject>(*m).reason;
    return std::nullopt;
  }
  // True when the server closes the connection (EOF or reset) within the timeout.
  bool closed_by_server() {
    const auto end = std::chrono::steady_clock::now() + timeout_;
    std::array<std::uint8_t, 4096> buf{};
    while (std::chrono::steady_clock::now() < end) {
      const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
      if (n == 0) return true;
      if (n < 0) return errno == ECONNRESET;
    }
    return false;
  }

  // Hello .. AuthResult.
  std::optional<protocol::AuthResult> handshake(const std::string& token, const std::string& id) {
    if (!send(protocol::Hello{{protocol::kProtocolVersion}, id, 1, "integration test peer"})) return std::nullopt;
    auto challenge = receive_as<protocol::Challenge>();
    if (!challenge) return std::nullopt;
    version = challenge->protocol_version;
    decoder_.set_versions(version, version);
    auto nonce = protocol::make_nonce();
    if (!nonce.ok()) return std::nullopt;
    send(protocol::AuthResponse{nonce.value(),
                                protocol::compute_auth_mac(token, challenge->server_nonce, nonce.value(), id)});
    return receive_as<protocol::AuthResult>();
  }

  // WorkRequest until a WorkLease (NoWork: ask again), at most `tries` times.
  std::optional<protocol::WorkLease> lease(std::uint32_t max, int tries = 50) {
    for (int k = 0; k < tries; ++k) {
      if (!send(protocol::WorkRequest{max})) return std::nullopt;
      auto m = receive();
      if (!m) return std::nullopt;
      if (auto* l = std::get_if<protocol::WorkLease>(&*m)) return *l;
      if (!std::holds_alternative<protocol::NoWork>(*m)) {
        last = protocol::message_type_name(protocol::message_type(*m));
        return std::nullopt;
      }
    }
    return std::nullopt;
  }

  std::string last;  // what came instead of the expected message

 private:
  int fd_ = -1;
  bool connected_ = false;
  std::chrono::milliseconds timeout_;
  protocol::FrameDecoder decoder_;
  std::vector<std::uint8_t> buffer_;
  std::size_t pos_ = 0;
};

// A frame header with the given fields and no body (for bad-header tests).
inline std::vector<std::uint8_t> raw_header(std::uint16_t version, std::uint16_t type, std::uint32_t length,
                                            std::uint32_t checksum = 0) {
  std::vector<std::uint8_t> h = {'S', 'T', 'R', 'D'};
  auto put = [&](std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) h.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  put(version, 2);
  put(type, 2);
  put(length, 4);
  put(checksum, 4);
  return h;
}

}  // namespace strider::integration
