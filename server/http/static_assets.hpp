#pragma once
// The dashboard page (server/http/assets/), compiled into the binary by
// server/http/CMakeLists.txt: no files to install, no network needed.
#include <string_view>

namespace strider::server::http {

struct StaticAsset {
  std::string_view path;          // "/dashboard.js"
  std::string_view content_type;  // "text/javascript; charset=utf-8"
  std::string_view body;
};

// The asset served at `path` ("/" is the page), or nullptr.
const StaticAsset* find_static_asset(std::string_view path);

}  // namespace strider::server::http
