#pragma once
// Plain loopback sockets for talking (and misbehaving) HTTP in tests: send
// any bytes, read what comes back until the server closes or a deadline.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "tests/support/socket_io.hpp"

namespace strider::server::http::testing {

class RawConnection {
 public:
  explicit RawConnection(unsigned short port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~RawConnection() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool connected() const { return connected_; }
  // False if the server has closed the connection (a reset counts too).
  bool send(const std::string& bytes) { return strider::testing::send_all(fd_, bytes.data(), bytes.size()); }
  // Reads until `until` appears in what was read (empty: until the server
  // closes), or `limit` passes.
  std::string read(std::chrono::milliseconds limit, const std::string& until = "") {
    const auto end = std::chrono::steady_clock::now() + limit;
    std::string out;
    char buf[4096];
    while (std::chrono::steady_clock::now() < end) {
      timeval tv{0, 50 * 1000};
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
      const auto n = ::recv(fd_, buf, sizeof buf, 0);
      if (n == 0) {
        closed_ = true;
        break;
      }
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) continue;
        closed_ = true;
        break;
      }
      out.append(buf, static_cast<std::size_t>(n));
      if (!until.empty() && out.find(until) != std::string::npos) break;
    }
    return out;
  }
  bool closed() const { return closed_; }

 private:
  int fd_ = -1;
  bool connected_ = false;
  bool closed_ = false;
};

// One request on a fresh connection, read until the server closes it.
inline std::string round_trip(unsigned short port, const std::string& bytes,
                            std::chrono::milliseconds limit = std::chrono::milliseconds(5000)) {
  RawConnection c(port);
  if (!c.connected() || !c.send(bytes)) return "";
  return c.read(limit);
}

inline std::string get_request(const std::string& target, const std::string& extra_headers = "") {
  return "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n" + extra_headers + "\r\n";
}

}  // namespace strider::server::http::testing
