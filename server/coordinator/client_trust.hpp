#pragma once
// How much of a client's work is spot-checked (BOINC-style adaptive
// replication, docs/server.md "Verification"): every result until the
// client has passed kChecksToTrust checks, then the run's fraction. A
// mismatch makes both clients of the dispute new again, whoever turns out
// right. Kept in memory, shared by all runs: after a server restart every
// client starts new.
#include <cstdint>
#include <unordered_map>

namespace strider::server {

class ClientTrust {
 public:
  static constexpr int kChecksToTrust = 5;

  // The share of `client`'s results to check in a run whose fraction is
  // `fraction` (0 disables checks for everyone).
  double check_rate(std::int64_t client, double fraction) const;
  // Another client reproduced one of `client`'s results bit for bit.
  void passed(std::int64_t client);
  // `client` was part of a mismatch.
  void disputed(std::int64_t client);
  int passed_checks(std::int64_t client) const;

 private:
  std::unordered_map<std::int64_t, int> passed_;
};

}  // namespace strider::server
