#include "server/http/static_assets.hpp"

#include <array>

namespace strider::server::http {
namespace {

// Generated: kDashboardHtml, kDashboardCss, kDashboardJs.
#include "dashboard_assets.inc"

const std::array<StaticAsset, 4> kAssets = {{
    {"/", "text/html; charset=utf-8", kDashboardHtml},
    {"/index.html", "text/html; charset=utf-8", kDashboardHtml},
    {"/dashboard.css", "text/css; charset=utf-8", kDashboardCss},
    {"/dashboard.js", "text/javascript; charset=utf-8", kDashboardJs},
}};

}  // namespace

const StaticAsset* find_static_asset(std::string_view path) {
  for (const auto& a : kAssets)
    if (a.path == path) return &a;
  return nullptr;
}

}  // namespace strider::server::http
