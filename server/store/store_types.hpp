#pragma once
// Records written to and read from the store. Units in the names; optional
// fields are NULL in the database.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/core/reported_metrics.hpp"

namespace strider::store {

enum class RunState { pending, running, paused, done, cancelled };
std::string_view to_string(RunState state);
std::optional<RunState> parse_run_state(std::string_view text);

// About one result in 33 of a trusted client: a client lying on every
// result is caught after ~33 of them, for ~3 % more evaluations.
inline constexpr double kDefaultSpotCheckFraction = 0.03;

struct RunInfo {
  std::string name;
  // Exactly one of the two: a species model (models.hash) or a synthetic
  // objective name (tests, benchmarks).
  std::optional<std::string> model_hash;
  std::optional<std::string> objective;
  RunState state = RunState::running;
  std::uint64_t seed = 0;
  // The optimiser's parameters in their text form (GaParams or CmaesParams
  // to_text(), as optimiser_kind says); the column keeps its first name.
  std::string ga_params;
  // "ga" or "cmaes": filled by StoreReader::run_info(); create_run stores
  // the kind() of the optimiser it is given and ignores this field.
  std::string optimiser_kind;
  std::optional<std::int64_t> parent_run;
  // Share of a trusted client's results re-evaluated by another client
  // (docs/server.md "Verification"); 0 disables spot checks.
  double spot_check_fraction = kDefaultSpotCheckFraction;
};

// What a simulator reports beside fitness (the reported metrics,
// common/core/reported_metrics.hpp), and the distance, which only in-process
// evaluation knows; all optional.
struct EvaluationMetrics {
  std::optional<bool> fell;
  std::optional<double> distance_m;
#define STRIDER_METRIC_FIELD(name) std::optional<double> name;
  STRIDER_REPORTED_METRICS(STRIDER_METRIC_FIELD)
#undef STRIDER_METRIC_FIELD
};

struct EvaluationResult {
  std::int64_t run = 0;
  int generation = 0;
  int index = 0;
  double fitness = 0.0;  // must be finite
  EvaluationMetrics metrics;
  std::optional<std::int64_t> client;  // clients.id
};

// One run as the listings show it (strider run list, status, best, the
// dashboard), from the runs row: its settings (the RunInfo it derives from,
// read by the one list in run_fields.hpp) and where it stands.
struct RunRow : RunInfo {
  std::int64_t id = 0;
  std::string species;      // the model's name, or the objective's
  std::string species_key;  // the model hash, or "objective:<name>" (as SpeciesBest::species)
  // From the parameters (their defaults if the stored text does not parse).
  int max_generations = 0;
  int population_size = 0;  // GA: every generation; CMA-ES: the first (0 = default)
  int generation = 0;
  std::int64_t evaluations = 0;
  std::optional<double> best_fitness;
  std::int64_t created_ms = 0;
  std::int64_t updated_ms = 0;
};

struct RunStatus {
  std::int64_t run = 0;
  std::string name;
  RunState state = RunState::pending;
  int generation = 0;                 // current generation
  int population = 0;                 // individuals in the current generation
  int generation_evaluated = 0;       // of those, with a fitness (elites included)
  std::int64_t evaluations = 0;       // results recorded over the run
  std::optional<double> best_fitness;       // best over the run
  std::optional<double> last_best_fitness;  // of the last completed generation
  std::optional<double> last_mean_fitness;
  std::int64_t leases_outstanding = 0;
};

struct GenomeRecord {
  std::int64_t run = 0;
  int generation = 0;
  int index = 0;
  double fitness = 0.0;
  std::string status;  // done / verified / ...
  std::vector<double> genes;
  EvaluationMetrics metrics;
  std::optional<std::int64_t> evaluated_by;
  std::optional<std::int64_t> verified_by;
};

struct SpeciesBest {
  std::string species;  // model hash, or "objective:<name>"
  std::string name;     // model name, or the objective name
  GenomeRecord best;
};

// Where a restarted server picks a run up: the optimiser state saved at the
// start of `generation` and every fitness recorded in that generation since.
struct ResumePoint {
  std::int64_t run = 0;
  RunState state = RunState::pending;
  int generation = 0;
  std::vector<std::uint8_t> optimiser_state;
  std::vector<std::pair<int, double>> results;  // (index, fitness), index order
  // Parallel to results: who evaluated each (clients.id) and whether a
  // second client has verified it.
  std::vector<std::optional<std::int64_t>> evaluated_by;
  std::vector<bool> verified;
};

// Written by the running server once a second (db/002_live_stats.sql).
struct RunLiveStats {
  std::int64_t run = 0;
  double evaluations_per_s = 0;
  std::int64_t clients_working = 0;
  std::int64_t leases_outstanding = 0;
  std::int64_t updated_ms = 0;
};

struct ServerHeartbeat {
  std::int64_t pid = 0;
  std::string listen;
  std::int64_t started_ms = 0;
  std::int64_t updated_ms = 0;
  std::int64_t clients_connected = 0;
  std::vector<RunLiveStats> runs;
};

// A lease as the server persists it (leases + lease_items rows): the lease
// id is chosen by the server; all individuals belong to one generation.
struct LeaseRecord {
  std::int64_t id = 0;
  std::int64_t run = 0;
  std::int64_t client = 0;  // clients.id
  int generation = 0;
  std::vector<int> indices;
  std::int64_t deadline_ms = 0;  // wall clock, informative (heartbeats extend it in memory only)
};

struct RecoveryReport {
  std::int64_t leases_expired = 0;       // outstanding leases found on open
  std::int64_t individuals_reissued = 0;  // leased individuals made pending again
  // The outstanding leases found on open that have lease_items rows, so the
  // server can re-create them (expired) and still accept their late results.
  std::vector<LeaseRecord> leases;
};

enum class CampaignState { running, paused, done, cancelled };
std::string_view to_string(CampaignState state);
std::optional<CampaignState> parse_campaign_state(std::string_view text);

// A campaign's settings and where it stands (db/005_campaigns.sql).
struct CampaignInfo {
  std::int64_t id = 0;
  std::string name;
  std::string model_hash;  // phase 1's model
  CampaignState state = CampaignState::running;
  int phase = 1;
  std::uint64_t seed = 0;
  std::string optimiser_kind;
  std::string optimiser_params;
  // Phase 1's tries: their own parameters (e.g. more generations), or the
  // rounds' optimiser_params when unset.
  std::optional<std::string> try_optimiser_params;
  // Phase 2's morphing rounds: their own optimiser (kind and parameters'
  // text), or optimiser_kind and optimiser_params when unset.
  struct OptimiserSpec {
    std::string kind;
    std::string params;
    bool operator==(const OptimiserSpec&) const = default;
  };
  std::optional<OptimiserSpec> morph_optimiser;
  int max_tries = 5;
  double spot_check_fraction = kDefaultSpotCheckFraction;  // every round's run's
  int min_rounds = 20;
  int max_rounds = 100;
  double plateau = 0.01;
  // Not the method's: when max_tries tries found no good-quality gait, up
  // to this many morphing rounds from the farthest try that stays up at
  // both steps, each from the latest that does, until one is good quality
  // (docs/campaigns.md "Bridging"). 0: the campaign ends, as the method's.
  int bridge_rounds = 0;
  std::optional<std::string> outcome;

  bool operator==(const CampaignInfo&) const = default;
};

struct CampaignRound {
  int round = 0;
  int phase = 1;
  std::int64_t run = 0;  // 0: an imported round (no run in this database; its best is below)
  std::string model_hash;
  // Set once the round is done (an imported round: from the record).
  std::vector<double> best_genes;
  std::optional<double> best_fitness;
  std::optional<bool> best_fell;
  std::optional<double> best_speed_m_s;
  std::optional<double> best_distance_m;
  std::optional<bool> good_quality;
  std::optional<std::int64_t> evaluations;  // what the round cost (its run's), once done
  std::optional<double> wall_s;
};

// What follows a finished round, written in one transaction
// (Store::advance_campaign).
struct CampaignAdvance {
  std::int64_t campaign = 0;
  int round = 0;  // the round that finished
  std::vector<double> best_genes;  // its best (empty if it has none)
  std::optional<double> best_fitness;
  std::optional<bool> best_fell;
  std::optional<double> best_speed_m_s, best_distance_m;
  bool good_quality = false;
  int phase = 1;  // the campaign's phase after this
  // A next round: its model (inserted if new) and run. Absent: the campaign
  // ends with `outcome`.
  struct Next {
    std::string model_hash, model_name, model_xml;
    RunInfo run;
  };
  std::optional<Next> next;
  std::string outcome;
};

// One recorded result of a generation (StoreReader::generation_results).
struct StoredResult {
  int index = 0;
  double fitness = 0.0;
  std::optional<std::int64_t> evaluated_by;
  bool verified = false;
};

struct FlaggedClient {
  std::int64_t id = 0;
  std::string name;
  std::string reason;
};

}  // namespace strider::store
