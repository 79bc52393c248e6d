#include "server/net/server.hpp"

#include <sys/resource.h>

#include <boost/asio/post.hpp>

#include "server/net/listen_address.hpp"

namespace strider::server {

std::uint64_t raise_open_file_limit() {
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) != 0) return 0;
  if (limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = limit.rlim_max;
    (void)::setrlimit(RLIMIT_NOFILE, &limit);
    (void)::getrlimit(RLIMIT_NOFILE, &limit);
  }
  return static_cast<std::uint64_t>(limit.rlim_cur);
}

Server::Server(boost::asio::io_context& io, store::Store& store)
    : io_(io), store_(store), acceptor_(io), watchdog_(io) {}

Server::~Server() {
  *alive_ = false;
  for (auto& [p, s] : std::unordered_map<const void*, std::shared_ptr<Session>>(sessions_)) s->close_now();
  if (context_.coordinator) context_.coordinator->stop();
}

Result<std::unique_ptr<Server>> Server::create(boost::asio::io_context& io, store::Store& store, ServerOptions options,
                                               LogSink log) {
  using R = Result<std::unique_ptr<Server>>;
  auto endpoint = parse_listen_address(options.listen);
  if (!endpoint.ok()) return endpoint.errors();
  if (!endpoint->address().is_loopback() && !options.token)
    return R::failure(Diagnostic{"--listen", 0, "", "",
                                 "refusing to listen on " + endpoint_text(endpoint.value()) +
                                     " without a token: any host that can reach it could submit results; "
                                     "give --token-file FILE, or listen on 127.0.0.1"});
  raise_open_file_limit();
  std::unique_ptr<Server> server(new Server(io, store));
  boost::system::error_code ec;
  auto& acceptor = server->acceptor_;
  const std::string where = endpoint_text(endpoint.value());
  auto fail = [&](const std::string& what) {
    return R::failure(Diagnostic{"--listen", 0, "", "", "cannot " + what + " " + where + ": " + ec.message()});
  };
  if (acceptor.open(endpoint->protocol(), ec); ec) return fail("open a socket for");
  if (acceptor.set_option(boost::asio::ip::tcp::acceptor::reuse_address(true), ec); ec) return fail("configure");
  if (acceptor.bind(endpoint.value(), ec); ec) return fail("bind");
  if (acceptor.listen(4096, ec); ec) return fail("listen on");
  const auto bound = acceptor.local_endpoint(ec);
  if (ec) return fail("read the address of");
  server->listening_ = endpoint_text(bound);
  server->port_ = bound.port();
  server->tick_ = options.coordinator.tick;

  server->context_.store = &store;
  server->context_.token = options.token;
  server->context_.limits = options.limits;
  server->context_.log = log;
  server->context_.coordinator = Coordinator::create(io, store, options.coordinator, log);
  server->context_.coordinator->set_listen(server->listening_);
  Server* raw = server.get();
  server->context_.closed = [raw](const void* session) { raw->sessions_.erase(session); };
  auto runs = server->context_.coordinator->start();
  if (!runs.ok()) return runs.errors();
  server->accept_more();
  server->schedule_watchdog();
  return server;
}

void Server::accept_more() {
  std::weak_ptr<bool> alive = alive_;
  acceptor_.async_accept([this, alive](const boost::system::error_code& ec, boost::asio::ip::tcp::socket socket) {
    if (alive.expired() || stopping_) return;
    if (ec) {
      // EMFILE and the like: log, keep the acceptor, try again on the next tick.
      if (ec != boost::asio::error::operation_aborted && context_.log)
        context_.log("accept failed: " + ec.message());
      if (ec == boost::asio::error::operation_aborted) return;
      auto retry = std::make_shared<boost::asio::steady_timer>(io_, std::chrono::milliseconds(100));
      retry->async_wait([this, alive, retry](const boost::system::error_code&) {
        if (!alive.expired() && !stopping_) accept_more();
      });
      return;
    }
    auto session = std::make_shared<Session>(std::move(socket), context_);
    sessions_[session.get()] = session;
    session->start();
    accept_more();
  });
}

void Server::schedule_watchdog() {
  watchdog_.expires_after(tick_);
  std::weak_ptr<bool> alive = alive_;
  watchdog_.async_wait([this, alive](const boost::system::error_code& ec) {
    if (ec || alive.expired()) return;
    const auto now = Session::Clock::now();
    std::vector<std::shared_ptr<Session>> all;
    all.reserve(sessions_.size());
    for (auto& [p, s] : sessions_) all.push_back(s);
    for (auto& s : all) s->check_deadline(now);
    if (stopped_ && sessions_.empty()) return;  // nothing left: let io.run() return
    schedule_watchdog();
  });
}

void Server::stop() {
  if (stopping_) return;
  stopping_ = true;
  boost::system::error_code ec;
  acceptor_.close(ec);
  if (context_.log) context_.log("stopping: no new connections or leases; draining");
  context_.coordinator->drain();
  // Every write submitted before this barrier commits (and posts its
  // acknowledgement) before the barrier's completion runs.
  std::weak_ptr<bool> alive = alive_;
  store_.writer().submit([](store::SqliteDb&) -> store::WriteResult { return std::int64_t{0}; },
                         [this, alive](const store::WriteResult&) {
                           boost::asio::post(io_, [this, alive] {
                             if (!alive.expired()) finish_stop();
                           });
                         });
}

void Server::finish_stop() {
  if (stopped_) return;
  stopped_ = true;
  context_.coordinator->stop();
  std::vector<std::shared_ptr<Session>> all;
  for (auto& [p, s] : sessions_) all.push_back(s);
  for (auto& s : all) s->shut_down();
  if (sessions_.empty()) watchdog_.cancel();
}

}  // namespace strider::server
