#pragma once
// What the coordinator sees of a client connection: it can queue messages to
// it and close it; the network layer (server/net/session) implements it.
// Used on the io thread only.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "common/protocol/messages.hpp"

namespace strider::server {

class ClientLink {
 public:
  virtual ~ClientLink() = default;
  // Queues a frame (framed with the negotiated version).
  virtual void send(const protocol::Message& message) = 0;
  // Sends Error(code, text), then closes once it is written.
  virtual void fail(protocol::ErrorCode code, const std::string& text) = 0;
  virtual bool is_open() const = 0;
  virtual const std::string& peer() const = 0;   // "127.0.0.1:40122"
  virtual std::int64_t client_id() const = 0;    // clients.id, known after the handshake
  virtual const std::string& client_name() const = 0;
};

using LinkPtr = std::shared_ptr<ClientLink>;

// One line of the server's log (no trailing newline).
using LogSink = std::function<void(std::string_view line)>;

}  // namespace strider::server
