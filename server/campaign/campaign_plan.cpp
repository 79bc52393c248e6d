#include "server/campaign/campaign_plan.hpp"

#include <algorithm>
#include <cstdio>

#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/model/model_variant.hpp"
#include "common/sim/gait_morph.hpp"
#include "common/sim/gait_quality.hpp"
#include "server/opt/optimizer_factory.hpp"

namespace strider::campaign {
namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

Diagnostic error(const store::CampaignInfo& c, std::string message) {
  return Diagnostic{"campaign " + std::to_string(c.id), 0, "", "", std::move(message)};
}

}  // namespace

bool bridging(const std::vector<store::CampaignRound>& rounds, std::size_t i) {
  if (i >= rounds.size() || rounds[i].phase != 2) return false;
  bool tried = false;
  for (std::size_t k = 0; k < i; ++k) {
    if (rounds[k].good_quality.value_or(false)) return false;
    tried = tried || rounds[k].phase == 1;
  }
  return tried;
}

std::optional<std::size_t> top_round(const std::vector<store::CampaignRound>& rounds, std::size_t n) {
  std::optional<std::size_t> top;
  for (std::size_t i = 0; i < n && i < rounds.size(); ++i)
    if (rounds[i].good_quality.value_or(false) && rounds[i].best_speed_m_s &&
        (!top || *rounds[i].best_speed_m_s > *rounds[*top].best_speed_m_s))
      top = i;
  return top;
}

std::optional<double> top_speed(const std::vector<store::CampaignRound>& rounds, std::size_t n) {
  const auto top = top_round(rounds, n);
  return top ? rounds[*top].best_speed_m_s : std::nullopt;
}

Result<std::optional<store::GenomeRecord>> round_best(
    const store::CampaignRound& r,
    const std::function<Result<std::optional<store::GenomeRecord>>(std::int64_t run)>& run_best) {
  if (r.run != 0) return run_best(r.run);
  if (r.best_genes.empty()) return std::optional<store::GenomeRecord>();
  store::GenomeRecord g;
  g.fitness = r.best_fitness.value_or(0);
  g.status = "imported";
  g.genes = r.best_genes;
  g.metrics.fell = r.best_fell;
  g.metrics.speed_m_s = r.best_speed_m_s;
  g.metrics.distance_m = r.best_distance_m;
  return std::optional<store::GenomeRecord>(std::move(g));
}

Result<bool> stays_up_at_half_step(const CompiledModel& model, const std::vector<double>& genes) {
  const auto half = sim::resimulate_at_step(model, genes, 0.5 * model.world.dt_s);
  if (!half.ok()) return half.errors();
  return !half.value().fell && !half.value().diverged;
}

std::optional<double> distance_m(const store::GenomeRecord& best) {
  if (best.metrics.distance_m) return best.metrics.distance_m;
  // Clients report fitness, not distance: a run that did not fall scores
  // exactly its (worst) distance, with no penalty.
  if (best.metrics.fell && !*best.metrics.fell) return best.fitness;
  return std::nullopt;
}

const std::string& try_params(const store::CampaignInfo& c) {
  return c.try_optimiser_params ? *c.try_optimiser_params : c.optimiser_params;
}

store::CampaignInfo::OptimiserSpec round_optimiser(const store::CampaignInfo& c, int phase) {
  if (phase == 1) return {c.optimiser_kind, try_params(c)};
  if (c.morph_optimiser) return *c.morph_optimiser;
  return {c.optimiser_kind, c.optimiser_params};
}

bool good_quality(const std::optional<store::GenomeRecord>& best, double bar_m) {
  if (!best || !best->metrics.fell || *best->metrics.fell) return false;
  const auto d = distance_m(*best);
  return d && *d >= bar_m;
}

// The round of `phase` whose best went farthest without falling (the first
// of equals), if any. A fallen best's distance (an imported round keeps it)
// is not "without falling".
const store::CampaignRound* farthest_upright(const std::vector<store::CampaignRound>& rounds, int phase) {
  const store::CampaignRound* far = nullptr;
  for (const store::CampaignRound& r : rounds)
    if (r.phase == phase && r.best_distance_m && r.best_fell != true &&
        (!far || *r.best_distance_m > *far->best_distance_m))
      far = &r;
  return far;
}

// How phase 1's tries fell short, for the outcome of a campaign that found
// no good-quality gait: the try whose best went farthest without falling,
// and why it does not count (under the bar, or a fall at half the step), or,
// when every try's best fell, how the last one did.
std::string farthest_try(const std::vector<store::CampaignRound>& rounds, const std::optional<store::GenomeRecord>& last,
                         double bar_m) {
  if (const store::CampaignRound* far = farthest_upright(rounds, 1)) {
    const auto try_number = std::count_if(rounds.begin(), rounds.end(), [&](const auto& r) {
      return r.phase == 1 && r.round <= far->round;
    });
    return "the farthest, try " + std::to_string(try_number) + ", went " + fmt("%.2f m", *far->best_distance_m) +
           " without falling" + (*far->best_distance_m >= bar_m ? " but fell at half the step" : "");
  }
  if (!last) return "the last try's best is missing";
  return "every try's best fell, the last at t = " + fmt("%.3f s", last->metrics.fall_time_s.value_or(0));
}

using BestLookup = std::function<Result<std::optional<store::GenomeRecord>>(const store::CampaignRound&)>;
using ModelLookup = std::function<Result<CompiledModel>(const store::CampaignRound&)>;

// A round's best stays up, from its model's start, at the step and at half
// the step: a gait a bridging round can morph from.
Result<bool> upright(const store::CampaignRound& r, const BestLookup& best_of, const ModelLookup& model_of) {
  if (!r.best_fell || *r.best_fell) return false;
  const auto best = best_of(r);
  if (!best.ok()) return best.errors();
  if (!best.value()) return false;
  const auto model = model_of(r);
  if (!model.ok()) return model.errors();
  return stays_up_at_half_step(model.value(), best.value()->genes);
}

// Where bridging starts: phase 1's farthest try whose best is upright
// (ties: the earlier try); none if no try's is.
Result<const store::CampaignRound*> bridge_start(const std::vector<store::CampaignRound>& rounds,
                                                 const BestLookup& best_of, const ModelLookup& model_of) {
  std::vector<const store::CampaignRound*> tries;
  for (const auto& r : rounds)
    if (r.phase == 1 && r.best_distance_m) tries.push_back(&r);
  std::stable_sort(tries.begin(), tries.end(),
                   [](const auto* x, const auto* y) { return *x->best_distance_m > *y->best_distance_m; });
  for (const auto* r : tries) {
    const auto up = upright(*r, best_of, model_of);
    if (!up.ok()) return up.errors();
    if (up.value()) return r;
  }
  return static_cast<const store::CampaignRound*>(nullptr);
}

// How the bridging rounds fell short, for the outcome of a bridge that
// found no good-quality gait.
std::string farthest_bridging_round(const std::vector<store::CampaignRound>& rounds) {
  const store::CampaignRound* far = farthest_upright(rounds, 2);
  if (!far) return "every bridging round's best fell";
  return "the farthest, round " + std::to_string(far->round) + ", went " + fmt("%.2f m", *far->best_distance_m) +
         " without falling";
}

Result<Plan> plan_next(const store::CampaignInfo& c, const std::vector<store::CampaignRound>& in_rounds,
                       const PlanInputs& inputs) {
  if (in_rounds.empty()) return Result<Plan>::failure(error(c, "has no rounds"));
  std::vector<store::CampaignRound> rounds = in_rounds;
  store::CampaignRound& last = rounds.back();
  const auto best = round_best(last, inputs.best_genome);
  if (!best.ok()) return best.errors();
  const auto round_model = [&](const std::string& hash) -> Result<CompiledModel> {
    const auto text = inputs.model_text(hash);
    if (!text.ok()) return text.errors();
    return load_model_text(text.value(), "model " + hash);
  };
  // The round's model holds the bar its best must reach.
  const auto last_model = round_model(last.model_hash);
  if (!last_model.ok()) return last_model.errors();
  const double bar_m = last_model.value().evaluation.good_quality_distance_m;
  last.good_quality = good_quality(best.value(), bar_m);
  if (*last.good_quality) {
    // A gait that falls at half the search step is the integrator's, not
    // the body's: it neither counts for the top speed nor seeds morphing.
    // A morphing round's fitness already includes it (step factors 1 and 0.5).
    const auto up = stays_up_at_half_step(last_model.value(), best.value()->genes);
    if (!up.ok()) return up.errors();
    last.good_quality = up.value();
  }
  if (best.value()) {
    last.best_speed_m_s = best.value()->metrics.speed_m_s;
    last.best_distance_m = distance_m(*best.value());
  }

  Plan plan;
  store::CampaignAdvance& a = plan.advance;
  a.campaign = c.id;
  a.round = last.round;
  a.best_speed_m_s = last.best_speed_m_s;
  a.best_distance_m = last.best_distance_m;
  a.good_quality = *last.good_quality;
  if (best.value()) {
    a.best_genes = best.value()->genes;
    a.best_fitness = best.value()->fitness;
    a.best_fell = best.value()->metrics.fell;
  }
  last.best_fell = a.best_fell;
  a.phase = c.phase;
  const int tries = static_cast<int>(std::count_if(rounds.begin(), rounds.end(), [](const auto& r) { return r.phase == 1; }));
  const auto first_good =
      std::find_if(rounds.begin(), rounds.end(), [](const auto& r) { return r.good_quality.value_or(false); });
  // Morphing rounds count from the first good-quality gait on; phase-2
  // rounds before it are bridging rounds.
  const int morph_rounds = first_good == rounds.end() ? 0 : static_cast<int>(rounds.end() - first_good) - 1;
  // Every phase-2 round so far is a bridging round while none is good quality.
  const int phase_two_rounds = static_cast<int>(rounds.size()) - tries;
  // The finished round's best and model are at hand; the others are looked up.
  const BestLookup lookup = [&](const store::CampaignRound& r) {
    return r.round == last.round ? best : round_best(r, inputs.best_genome);
  };
  const ModelLookup model_of = [&](const store::CampaignRound& r) {
    return r.round == last.round ? last_model : round_model(r.model_hash);
  };

  std::string model_hash = c.model_hash;
  std::vector<std::vector<double>> initial;
  std::optional<std::int64_t> parent;
  // The round the next one is morphed from, if any, and whether the next
  // one is a bridging round (no round is good quality yet).
  const store::CampaignRound* source = nullptr;
  const bool bridging_next = first_good == rounds.end();
  const std::string no_gait = "no good-quality gait (" + sim::describe_good_quality(last_model.value()) + ") in " +
                              std::to_string(tries) + (tries == 1 ? " try" : " tries");
  if (c.phase == 1 && !a.good_quality) {
    if (tries >= c.max_tries) {
      const std::string none = no_gait + "; " + farthest_try(rounds, best.value(), bar_m);
      if (c.bridge_rounds == 0) {
        a.outcome = none;
        return plan;
      }
      const auto start = bridge_start(rounds, lookup, model_of);
      if (!start.ok()) return start.errors();
      if (!start.value()) {
        a.outcome =
            none + "; no try's best stays up at both the step and half the step, so there is nothing to bridge from";
        return plan;
      }
      a.phase = 2;
      source = start.value();
    }
  } else {
    a.phase = 2;
    if (bridging_next) {
      // Bridging: no round is good quality yet. Morph from the latest
      // bridging round whose best stays up at both steps, else from the try
      // the bridge started from.
      const bool done = phase_two_rounds >= c.bridge_rounds;
      for (auto r = rounds.rbegin(); !done && r != rounds.rend() && r->phase == 2; ++r) {
        const auto up = upright(*r, lookup, model_of);
        if (!up.ok()) return up.errors();
        if (up.value()) {
          source = &*r;
          break;
        }
      }
      if (!source) {
        const auto start = bridge_start(rounds, lookup, model_of);
        if (!start.ok()) return start.errors();
        if (!start.value())
          return Result<Plan>::failure(error(c, "is bridging but no try's best stays up at both steps"));
        if (done) {
          a.outcome = no_gait + " and " + std::to_string(phase_two_rounds) +
                      (phase_two_rounds == 1 ? " bridging round" : " bridging rounds") + " from try round " +
                      std::to_string(start.value()->round) + "; " + farthest_bridging_round(rounds);
          return plan;
        }
        source = start.value();
      }
    } else {
      if (morph_rounds >= c.min_rounds) {
        const auto now = top_speed(rounds, rounds.size());
        const auto before = top_speed(rounds, rounds.size() - std::min<std::size_t>(kPlateauRounds, rounds.size()));
        if (now && before && *now - *before < c.plateau * *before) {
          a.outcome = "plateau: top speed " + fmt("%.3f m/s", *now) + " gained " + fmt("%.2f %%", 100 * (*now - *before) / *before) +
                      " over the last " + std::to_string(kPlateauRounds) + " rounds (threshold " + fmt("%.2f %%", 100 * c.plateau) + ")";
          return plan;
        }
      }
      if (morph_rounds >= c.max_rounds) {
        a.outcome = "round limit: " + std::to_string(morph_rounds) + " morphing rounds (max_rounds)";
        return plan;
      }
      // Morph from the latest good-quality round (this one, unless it fell).
      source = &*std::find_if(rounds.rbegin(), rounds.rend(), [](const auto& r) { return r.good_quality.value_or(false); });
    }
  }
  if (source) {
    const auto source_best = lookup(*source);
    if (!source_best.ok()) return source_best.errors();
    if (!source_best.value()) return Result<Plan>::failure(error(c, "round " + std::to_string(source->round) + " has no best"));
    const auto model = model_of(*source);
    if (!model.ok()) return model.errors();
    // Database ids stay out of the model text: an imported campaign must
    // make the same models (same hashes) as the one it came from.
    const std::string label = "the best gait of campaign round " + std::to_string(source->round) + " on model " +
                              source->model_hash.substr(0, 12);
    // Each round since the source that was not good quality steps one whole
    // cycle back along the source gait: an earlier, usually slower state.
    const auto cycles_back = static_cast<std::size_t>(
        std::count_if(rounds.begin(), rounds.end(), [&](const auto& r) { return r.phase == 2 && r.round > source->round; }));
    auto morphed = sim::morph_model(model.value(), source_best.value()->genes, label, cycles_back);
    if (!morphed.ok()) {
      if (cycles_back == 0) return morphed.errors();
      a.outcome = "gait morphing found no good-quality gait from the ends of the last " + std::to_string(cycles_back) +
                  " whole cycles of round " + std::to_string(source->round) + "'s best (" +
                  morphed.errors().front().message + ")";
      return plan;
    }
    // A good-quality best on a cycle-time bound: the bound, not the body,
    // may limit it, so the next round's bound moves out by the widening rule.
    const double cycle_s = source_best.value()->genes.front();
    if (const auto side = sim::cycle_time_bound_binding(morphed.value().model, cycle_s)) {
      auto widened = sim::widen_cycle_time_bound(
          morphed.value().model, *side,
          "campaign round " + std::to_string(last.round + 1) + ": " +
              sim::describe_binding(morphed.value().model, *side) + " was binding");
      if (!widened.ok()) return widened.errors();
      morphed.value().model = std::move(widened).value();
    }
    // A round counts only if its best stays up at half the step, so a
    // morphing round searches for that: its fitness is the worst of the
    // step and half the step (the first try's search stays cheap).
    if (morphed.value().model.evaluation.step_factors == std::vector<double>{1.0}) {
      ModelVariant robust;
      robust.reason = "campaign morphing round: fitness is the worst of the step and half the step";
      robust.step_factors = std::vector<double>{1.0, 0.5};
      auto r = make_model_variant(morphed.value().model, robust);
      if (!r.ok()) return r.errors();
      morphed.value().model = std::move(r).value();
    }
    model_hash = morphed.value().model.content_hash;
    a.next.emplace();
    a.next->model_hash = model_hash;
    a.next->model_name = morphed.value().model.name;
    a.next->model_xml = morphed.value().model.text;
    initial.push_back(source_best.value()->genes);
    if (source->run) parent = source->run;
  }

  // The next round's run.
  const int round = last.round + 1;
  if (!a.next) {
    a.next.emplace();
    a.next->model_hash = model_hash;
    const auto text = inputs.model_text(model_hash);
    if (!text.ok()) return text.errors();
    a.next->model_xml = text.value();
  }
  const auto model = load_model_text(a.next->model_xml, "model " + model_hash);
  if (!model.ok()) return model.errors();
  a.next->model_name = model.value().name;
  const std::vector<opt::GeneBound> bounds = genome::GenomeLayout(model.value()).all_bounds();
  const std::uint64_t seed = c.seed + kRoundSeedStride * static_cast<std::uint64_t>(round);
  const store::CampaignInfo::OptimiserSpec spec = round_optimiser(c, a.phase);
  auto optimizer = opt::create_optimizer(spec.kind, spec.params, bounds, seed, initial);
  if (!optimizer.ok()) return optimizer.errors();
  plan.optimizer = std::move(optimizer).value();
  store::RunInfo& run = a.next->run;
  run.name = c.name + " round " + std::to_string(round) + (a.phase == 1 ? " (try " + std::to_string(tries + 1) + ")"
                                                                 : bridging_next ? " (bridge)" : " (morph)");
  run.model_hash = model_hash;
  run.state = store::RunState::pending;
  run.seed = seed;
  run.ga_params = spec.params;
  run.optimiser_kind = spec.kind;
  run.parent_run = parent;
  run.spot_check_fraction = c.spot_check_fraction;
  return plan;
}

}  // namespace strider::campaign
