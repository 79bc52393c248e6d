#pragma once
// Writing to a raw socket in the tests that speak to a server byte by byte
// (HTTP, the wire protocol): all of a buffer, or false once the peer has
// closed the connection (a reset counts too), never SIGPIPE.
#include <sys/socket.h>

#include <cstddef>

namespace strider::testing {

inline bool send_all(int fd, const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::send(fd, bytes + done, size - done, MSG_NOSIGNAL);
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace strider::testing
