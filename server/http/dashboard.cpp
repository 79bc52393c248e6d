#include "server/http/dashboard.hpp"

#include "server/net/listen_address.hpp"

namespace strider::server::http {

Result<bool> check_dashboard_options(const DashboardOptions& options) {
  auto endpoint = parse_listen_address(options.listen);
  if (!endpoint.ok()) return endpoint.errors();
  auto refuse = [](const std::string& why) { return Result<bool>::failure(Diagnostic{"--http", 0, "", "", why}); };
  if (options.auth.token) return true;
  if (!options.auth.loopback_without_token)
    return refuse("the dashboard needs the cluster token (--token-file FILE), or --http-no-token-on-loopback "
                  "to let browsers on this machine in without one");
  if (!endpoint->address().is_loopback())
    return refuse("refusing to serve the dashboard on " + endpoint_text(endpoint.value()) +
                  " without a token: browsers on other machines could never log in; give --token-file FILE, "
                  "or serve it on 127.0.0.1");
  return true;
}

Result<std::unique_ptr<Dashboard>> Dashboard::start(const std::string& db_path, DashboardOptions options,
                                                    std::shared_ptr<LiveBoard> live, LogSink log) {
  auto checked = check_dashboard_options(options);
  if (!checked.ok()) return checked.errors();
  auto api = DashboardApi::open(db_path, std::move(live));
  if (!api.ok()) return api.errors();
  std::unique_ptr<Dashboard> d(new Dashboard());
  d->auth_ = options.auth;
  d->api_ = std::move(api).value();
  Dashboard* raw = d.get();
  auto http = HttpServer::start(
      options.listen, options.limits,
      [raw](const HttpRequest& request) { return route(request, raw->auth_, *raw->api_); }, std::move(log));
  if (!http.ok()) return http.errors();
  d->http_ = std::move(http).value();
  return d;
}

}  // namespace strider::server::http
