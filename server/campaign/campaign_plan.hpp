#pragma once
// What a campaign does once its open round's run is done (the method's
// procedure, docs/campaigns.md). A round is good quality when its best does
// not fall within the time limit, covers at least the model's bar (the
// method's 15 m unless the model sets another), and still stays up
// when re-simulated at half the campaign's step, world dt_s (else it is the
// integrator's gait, not the body's).
// - phase 1: the round's best is good quality -> phase 2 starts; otherwise
//   another independent run on the same model with the next seed, up to
//   max_tries runs; after that the campaign ends, saying so, unless it has
//   bridge_rounds (not the method's): then up to that many phase-2
//   "bridging" rounds morph from the farthest try whose best stays up at
//   the step and at half the step, each from the latest bridging round
//   that does (one cycle further back for each since that did not), until
//   one is good quality; the morphing rounds count from that one;
// - phase 2 (gait morphing): the next round's model is the last
//   good-quality round's model with its start state taken from that round's
//   best at the end of its last whole cycle (sim::morph_model), and its first
//   genome is that best; its fitness is the worst of the step and half the
//   step (a round counts only if its best stays up at half the step, so it
//   searches for that). Each round since that was not good quality steps
//   one whole cycle back along the same gait (an earlier, usually slower
//   state; a cycle end whose state is not a valid start is passed over);
//   when no cycle is left the campaign ends, saying so. When that
//   best's cycle time sits on a bound, the
//   bound moves out by the widening rule (sim::kWidenFactor); the campaign ends once it has min_rounds phase-2
//   rounds and its top speed gained less than `plateau` (a fraction) over
//   the last 3 rounds, or at max_rounds.
// Pure decision plus the morph simulation: no store, no network, so it is
// the same on every server and in tests. Deterministic: round r runs with
// seed campaign seed + kRoundSeedStride x r.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "common/model/model.hpp"
#include "server/opt/optimizer.hpp"
#include "server/store/store_types.hpp"

namespace strider::campaign {

inline constexpr std::uint64_t kRoundSeedStride = 7919;
inline constexpr int kPlateauRounds = 3;

struct Plan {
  store::CampaignAdvance advance;
  std::unique_ptr<opt::Optimizer> optimizer;  // of the next round, if any
};

// Lookups the plan needs: the best genome of a run, a model's text by hash.
struct PlanInputs {
  std::function<Result<std::optional<store::GenomeRecord>>(std::int64_t run)> best_genome;
  std::function<Result<std::string>(const std::string& hash)> model_text;
};

// Whether round i is a bridging round: a morphing round (phase 2) after
// tries and with no good-quality round before it (it morphed from a try, or
// a bridging round, that was not good quality).
bool bridging(const std::vector<store::CampaignRound>& rounds, std::size_t i);

// A best's distance: the recorded one, or its fitness if it did not fall
// (clients report fitness; unpenalised, it is the distance). Nothing for a
// fallen best without a recorded distance.
std::optional<double> distance_m(const store::GenomeRecord& best);
// The fastest good-quality round among the first n rounds (all by
// default), as an index into rounds; the first of equals. Its speed is the
// campaign's top speed.
std::optional<std::size_t> top_round(const std::vector<store::CampaignRound>& rounds,
                                     std::size_t n = static_cast<std::size_t>(-1));
std::optional<double> top_speed(const std::vector<store::CampaignRound>& rounds,
                                std::size_t n = static_cast<std::size_t>(-1));

// A round's best: its run's best recorded genome (run_best), or, for an
// imported round (no run here), the best kept with the round.
Result<std::optional<store::GenomeRecord>> round_best(
    const store::CampaignRound& round,
    const std::function<Result<std::optional<store::GenomeRecord>>(std::int64_t run)>& run_best);

// The campaign's step check: the genome, from the nominal start, still stays
// up (no fall, no divergence) at half the model's step, world dt_s.
Result<bool> stays_up_at_half_step(const CompiledModel& model, const std::vector<double>& genes);

// The optimiser parameters of phase 1's tries: their own when the campaign
// has them, else the rounds'.
const std::string& try_params(const store::CampaignInfo& c);

// The optimiser (kind and parameters) of a round in `phase`: phase 1's
// tries as try_params says; a morphing round the campaign's morph optimiser
// when it has one, else the campaign's optimiser.
store::CampaignInfo::OptimiserSpec round_optimiser(const store::CampaignInfo& c, int phase);

// Whether a run's best, as reported, is good quality (no fall, at least
// bar_m, the round model's good_quality_distance_m); plan_next adds the
// half-step check.
bool good_quality(const std::optional<store::GenomeRecord>& best, double bar_m);

// Precondition: rounds is the campaign's rounds in order, the last one open
// and its run done. An error only if a lookup, the morph or the optimiser
// fails (the campaign then waits; the server logs it).
Result<Plan> plan_next(const store::CampaignInfo& campaign, const std::vector<store::CampaignRound>& rounds,
                       const PlanInputs& inputs);

}  // namespace strider::campaign
