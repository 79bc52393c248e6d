#pragma once
// strider-server --http ADDR:PORT: the dashboard (docs/dashboard.md), an
// HttpServer on its own thread answering with the router, the page and the
// DashboardApi. The coordinator only publishes its live figures to the
// LiveBoard; everything else is read from the database file.
#include <memory>
#include <string>

#include "common/core/result.hpp"
#include "server/coordinator/live_board.hpp"
#include "server/http/dashboard_api.hpp"
#include "server/http/dashboard_auth.hpp"
#include "server/http/http_server.hpp"

namespace strider::server::http {

struct DashboardOptions {
  std::string listen;  // ADDR:PORT
  AuthPolicy auth;
  HttpLimits limits;
};

// Refuses what would leave the dashboard open to anyone, or closed to
// everyone: no token without the loopback flag; the loopback flag without
// a token on an address other than loopback.
Result<bool> check_dashboard_options(const DashboardOptions& options);

class Dashboard {
 public:
  static Result<std::unique_ptr<Dashboard>> start(const std::string& db_path, DashboardOptions options,
                                                  std::shared_ptr<LiveBoard> live, LogSink log);
  const std::string& listening() const { return http_->listening(); }
  unsigned short port() const { return http_->port(); }
  void stop() { http_->stop(); }

 private:
  Dashboard() = default;
  AuthPolicy auth_;
  std::unique_ptr<DashboardApi> api_;
  std::unique_ptr<HttpServer> http_;  // last: stopped before the API goes
};

}  // namespace strider::server::http
