#pragma once
// Read-only queries on their own connection (WAL: readers never block the
// writer and see only committed data). One StoreReader per thread. Each
// query runs in one read transaction, so it sees a single snapshot.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "server/store/sqlite_db.hpp"
#include "server/store/store_types.hpp"

namespace strider::store {

class StoreReader {
 public:
  static Result<std::unique_ptr<StoreReader>> open(const std::string& path);

  // O(log n) in the table sizes: runs row, the last completed generations
  // row, the current generation's rows, the partial index of outstanding leases.
  Result<RunStatus> run_status(std::int64_t run);
  Result<std::vector<std::int64_t>> runs_in_state(RunState state);
  // Best verified genome of each species (model hash or objective) that has
  // one; uses the partial index of verified rows. Ties: lower run, then
  // earlier generation, then lower index. Sorted by species.
  Result<std::vector<SpeciesBest>> best_verified_per_species();
  // The run's best recorded genome (verified or not), if any result exists.
  Result<std::optional<GenomeRecord>> best_genome(std::int64_t run);
  Result<GenomeRecord> individual(std::int64_t run, int generation, int index);
  Result<ResumePoint> resume_point(std::int64_t run);
  Result<int> schema_version();
  // The run's definition (name, model hash or objective, state, seed, params).
  Result<RunInfo> run_info(std::int64_t run);
  // Every run (or only `only`) in id order, in one query.
  Result<std::vector<RunRow>> run_rows(std::optional<std::int64_t> only = std::nullopt);
  // The optimiser state saved at the start of a generation, if kept.
  Result<std::optional<std::vector<std::uint8_t>>> generation_state(std::int64_t run, int generation);
  // The results recorded in a generation (carried elites excluded), index order.
  Result<std::vector<StoredResult>> generation_results(std::int64_t run, int generation);
  // The earliest generation holding a result of `client` that no other
  // client has verified, counted from the generation of its last verified
  // result in the run ("since its last passed check"); nothing if none.
  Result<std::optional<int>> first_unchecked_generation(std::int64_t run, std::int64_t client);
  // The model text stored under a hash, or nothing.
  Result<std::optional<std::string>> model_xml(const std::string& hash);
  // Every client flagged as untrustworthy, in id order.
  Result<std::vector<FlaggedClient>> flagged_clients();
  // The highest lease id in [lo, hi], or nothing (rowid range: O(log n)).
  Result<std::optional<std::int64_t>> max_lease_id(std::int64_t lo, std::int64_t hi);
  // The best fitness among the run's verified individuals, if any.
  Result<std::optional<double>> best_verified_fitness(std::int64_t run);
  // The running server's last heartbeat with every run's live statistics;
  // nothing if no server ever ran on this database.
  Result<std::optional<ServerHeartbeat>> server_heartbeat();

  // Every campaign, in id order, and one campaign's rounds in round order.
  Result<std::vector<CampaignInfo>> campaigns();
  Result<CampaignInfo> campaign(std::int64_t campaign);
  Result<std::vector<CampaignRound>> campaign_rounds(std::int64_t campaign);

  SqliteDb& db() { return db_; }

 private:
  explicit StoreReader(SqliteDb db) : db_(std::move(db)) {}
  SqliteDb db_;
};


}  // namespace strider::store
