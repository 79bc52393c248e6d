#pragma once
// The dashboard's JSON API (docs/dashboard.md): runs, campaigns, clients,
// progress curves and best gaits. Reads the database through a read
// connection of its own (never the writer), the coordinator's live figures
// through its LiveBoard, and gaits through a GaitCache. Used on the HTTP
// thread only.
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "common/core/result.hpp"
#include "server/coordinator/live_board.hpp"
#include "server/http/gait_cache.hpp"
#include "server/http/http_router.hpp"
#include "server/store/store_reader.hpp"

namespace strider::server::http {

// Most points of a progress curve sent at once.
inline constexpr std::size_t kMaxCurvePoints = 2000;

class DashboardApi : public ApiHandler {
 public:
  // `live` may be null (no coordinator: every live figure is 0).
  static Result<std::unique_ptr<DashboardApi>> open(const std::string& db_path, std::shared_ptr<LiveBoard> live);

  HttpResponse get(std::string_view path) override;

 private:
  DashboardApi(std::unique_ptr<store::StoreReader> reader, std::shared_ptr<LiveBoard> live)
      : reader_(std::move(reader)), live_(std::move(live)) {}
  Result<nlohmann::json> runs_json();
  Result<nlohmann::json> campaigns_json(std::optional<std::int64_t> only);
  nlohmann::json clients_json();
  HttpResponse overview();
  HttpResponse generations(std::int64_t run);
  HttpResponse run_gait(std::int64_t run);
  HttpResponse round_gait(std::int64_t campaign, std::int64_t round);
  // The gait of a stored genome on a stored model, or "computing".
  HttpResponse gait_response(const std::string& model_hash, const store::GenomeRecord& best, nlohmann::json source);

  std::unique_ptr<store::StoreReader> reader_;
  std::shared_ptr<LiveBoard> live_;
  GaitCache gaits_;
};

}  // namespace strider::server::http
