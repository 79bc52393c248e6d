#include "server/coordinator/client_trust.hpp"

namespace strider::server {

double ClientTrust::check_rate(std::int64_t client, double fraction) const {
  if (fraction <= 0) return 0;
  return passed_checks(client) < kChecksToTrust ? 1.0 : fraction;
}

void ClientTrust::passed(std::int64_t client) { ++passed_[client]; }

void ClientTrust::disputed(std::int64_t client) { passed_[client] = 0; }

int ClientTrust::passed_checks(std::int64_t client) const {
  auto it = passed_.find(client);
  return it == passed_.end() ? 0 : it->second;
}

}  // namespace strider::server
