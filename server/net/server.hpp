#pragma once
// The GA server: a TCP acceptor, a Session per client, the Coordinator, and
// a watchdog tick; everything on the one thread running the io_context.
//
//   boost::asio::io_context io;                 // outlives the store
//   auto store = store::Store::open(path);      // outlives the server
//   auto server = Server::create(io, *store, options, log);
//   io.run();                                   // returns after stop()
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>

#include "common/core/result.hpp"
#include "server/coordinator/coordinator.hpp"
#include "server/net/session.hpp"
#include "server/store/store.hpp"

namespace strider::server {

struct ServerOptions {
  std::string listen = "127.0.0.1:0";  // ADDR:PORT; port 0 = any free port
  // The shared token. Required for any address other than loopback.
  std::optional<std::string> token;
  CoordinatorOptions coordinator;
  SessionLimits limits;
};

class Server {
 public:
  // Binds, loads the active runs and starts accepting. Refuses a
  // non-loopback address without a token.
  static Result<std::unique_ptr<Server>> create(boost::asio::io_context& io, store::Store& store,
                                                ServerOptions options, LogSink log);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // The bound address, "127.0.0.1:PORT".
  const std::string& listening() const { return listening_; }
  unsigned short port() const { return port_; }
  Coordinator& coordinator() { return *context_.coordinator; }
  std::size_t sessions() const { return sessions_.size(); }

  // Graceful stop (signal handler): stops accepting and leasing, lets the
  // results already being committed be acknowledged, then sends Error(6)
  // "server shutting down" to every client and closes; the io_context runs
  // out of work within about two seconds. Idempotent; io thread only.
  void stop();

 private:
  Server(boost::asio::io_context& io, store::Store& store);
  void accept_more();
  void schedule_watchdog();
  void finish_stop();

  boost::asio::io_context& io_;
  store::Store& store_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer watchdog_;
  std::chrono::milliseconds tick_{1000};
  SessionContext context_;
  std::string listening_;
  unsigned short port_ = 0;
  bool stopping_ = false;
  bool stopped_ = false;
  std::unordered_map<const void*, std::shared_ptr<Session>> sessions_;
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
};

// Raises RLIMIT_NOFILE to its hard limit (thousands of connections); returns
// the new soft limit.
std::uint64_t raise_open_file_limit();

}  // namespace strider::server
