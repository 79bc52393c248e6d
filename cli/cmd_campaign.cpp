// strider campaign create | list | status | pause | resume | cancel | extend: the
// method's whole procedure (repeat until good quality, then gait morphing)
// as one job the server runs round after round (docs/campaigns.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/campaign_record.hpp"
#include "cli/campaign_settings_json.hpp"
#include "cli/command_actions.hpp"
#include "cli/gait_check.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/gait_json.hpp"
#include "cli/install_paths.hpp"
#include "cli/json_output.hpp"
#include "cli/optimiser_flags.hpp"
#include "cli/run_settings.hpp"
#include "cli/service_db.hpp"
#include "common/genome/genome_file.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/gait_quality.hpp"
#include "server/campaign/campaign_plan.hpp"
#include "server/opt/optimizer_factory.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage =
    "usage: strider campaign create --db FILE (--species NAME | --model FILE) [--seed S] [--name NAME]\n"
    "                               [--optimiser ga|cmaes] [--population N] [--generations N]\n"
    "                               [--max-tries 5] [--try-generations N] [--bridge-rounds 0]\n"
    "                               [--min-rounds 20] [--max-rounds 100]\n"
    "                               [--morph-optimiser ga|cmaes] [--morph-population N] [--morph-generations N]\n"
    "                               [--morph-sigma0 F] (and --morph- before any optimiser flag)\n"
    "                               [--plateau 0.01] [--spot-check-fraction 0.03]\n"
    "                               [--dt S] [--robust E] [--step-robust] [--fall-penalty F]\n"
    "                               [--good-quality-distance M]\n"
    "                               (and the optimiser flags of strider run create)\n"
    "       strider campaign list --db FILE [--json]\n"
    "       strider campaign status --db FILE --campaign ID [--json]\n"
    "       strider campaign pause|resume|cancel --db FILE --campaign ID\n"
    "       strider campaign extend --db FILE --campaign ID [--max-tries N] [--bridge-rounds K]\n"
    "       strider campaign export --db FILE --campaign ID -o DIR\n"
    "       strider campaign import DIR --db FILE [--rounds N] [--name NAME] [--morph-FLAG V ...]\n"
    "  create  stores the model and the campaign with its first run; prints the campaign id.\n"
    "          Phase 1: independent runs (seed S, S + 7919, ...) until one's best is good\n"
    "          quality (no fall, >= 15 m, or --good-quality-distance M), at most --max-tries, each\n"
    "          of at most --try-generations generations (default: --generations, as every\n"
    "          round). --bridge-rounds K (not the method's; default 0): when no try is good\n"
    "          quality, up to K morphing rounds from the farthest try that stays up at both\n"
    "          steps, each from the latest round that does, until one is good quality.\n"
    "          Phase 2: each round starts from the last good-quality best's\n"
    "          end-of-cycle state (gait morphing), until at least --min-rounds rounds and the\n"
    "          top speed gained < --plateau (fraction) over the last 3 rounds, or --max-rounds.\n"
    "          A running server runs the rounds, each with --spot-check-fraction (as strider\n"
    "          run create).\n"
    "          --morph-FLAG: the morphing rounds' own optimiser (e.g. --morph-optimiser cmaes\n"
    "          --morph-sigma0 0.05: a local search around the previous best); with the same\n"
    "          optimiser as the tries, the other optimiser flags carry over.\n"
    "  list    one line per campaign: id, name, state, phase, rounds, top speed\n"
    "  status  the campaign and every round: run, phase, model, best speed and distance\n"
    "  pause, resume, cancel  the campaign together with the run of its open round\n"
    "  extend  more tries for a campaign that ended in phase 1 without a good-quality gait\n"
    "          (the method repeats runs until one is): up to N in all, the next with the next\n"
    "          seed, as if created with --max-tries N; or bridging rounds (--bridge-rounds K,\n"
    "          as if created with it; also for a campaign that ended while bridging); a running\n"
    "          server plans the next round\n"
    "  export  the campaign record in DIR: campaign.json (settings, outcome, every round's seed,\n"
    "          evaluations, wall time, best genome and its re-simulated metrics and checks, the\n"
    "          clients' build fingerprints), rounds/round-NN.xml|.genome (each round's model and\n"
    "          best), top.xml, top.genome and top-kinematics.csv (the top-speed round's)\n"
    "  import  a record (export's DIR), every value checked and every best re-simulated first;\n"
    "          a running server continues it from its last completed round. --rounds N: only\n"
    "          its first N completed rounds, the campaign as it stood then, running again;\n"
    "          --morph-FLAG (as create): new settings for its morphing rounds, while every kept\n"
    "          round is a try (a comparison of round designs from the same tries)\n";

constexpr CommandErrors kErrors{"campaign"};
int fail(const std::string& message, int status = 2) { return kErrors.fail(message, status); }

int fail_diagnostics(const Diagnostics& errors) { return kErrors.fail_diagnostics(errors); }

std::optional<long long> parse_id(const std::string& text) {
  const auto id = service::parse_run_id(text);  // the same rule: a positive integer
  return id ? std::optional<long long>(*id) : std::nullopt;
}

// The flags that choose an optimiser and its parameters; each also has a
// --morph- twin for the morphing rounds.
const std::vector<std::string> kOptimiserFlags = {
    "--optimiser",           "--population",     "--generations",       "--elite",  "--tournament", "--crossover",
    "--mutation-probability", "--mutation-sigma", "--stall-generations", "--sigma0", "--restarts"};

std::string morph_twin(const std::string& flag) { return "--morph-" + flag.substr(2); }

using OptimiserSpec = store::CampaignInfo::OptimiserSpec;

// The morphing rounds' optimiser from the --morph- twins given, over `base`,
// the optimiser they would run otherwise (create: the campaign's; import:
// the record's morphing one): a flag not given keeps base's value when the
// optimiser stays the same, else the new one's default. Nothing when no twin
// is given; a usage error goes to *error.
Result<std::optional<OptimiserSpec>> morph_optimiser(const ParsedArgs& a, const OptimiserSpec& base,
                                                     std::string* error) {
  bool any = false;
  for (const std::string& f : kOptimiserFlags) any = any || a.has(morph_twin(f));
  if (!any) return std::optional<OptimiserSpec>();
  const std::string kind = a.value(morph_twin("--optimiser")).value_or(base.kind);
  if (kind != "ga" && kind != "cmaes") {
    *error = "--morph-optimiser '" + kind + "' is not ga or cmaes";
    return std::optional<OptimiserSpec>();
  }
  ParsedArgs m;
  for (const std::string& f : kOptimiserFlags)
    if (const auto v = a.value(morph_twin(f)); v && f != "--optimiser") m.values[f] = *v;
  const Result<std::string> params = optimiser_params(m, kind, error, kind == base.kind ? base.params : "");
  if (!error->empty()) *error = "--morph-" + error->substr(2);
  if (!params.ok()) return params.errors();
  return std::optional<OptimiserSpec>(OptimiserSpec{kind, params.value()});
}

int campaign_create(const std::vector<std::string>& args) {
  FlagSpec flags{{"--db", "--species", "--model", "--seed", "--name", "--max-tries", "--try-generations",
                  "--bridge-rounds", "--min-rounds",
                  "--max-rounds", "--plateau", "--dt", "--robust", "--fall-penalty", "--good-quality-distance",
                  "--spot-check-fraction"},
                 {"--help", "--step-robust"}};
  for (const std::string& f : kOptimiserFlags) {
    flags.with_value.insert(f);
    flags.with_value.insert(morph_twin(f));
  }
  const ParsedArgs a = parse_args(args, flags);
  if (auto stop = check_usage(a, kUsage, {"--db"}, kErrors)) return *stop;
  if (a.has("--species") == a.has("--model")) return fail(std::string("give exactly one of --species and --model\n") + kUsage);
  const auto seed = parse_u64(a.value("--seed").value_or("1"));
  if (!seed) return fail("--seed '" + *a.value("--seed") + "' is not a seed (a non-negative integer below 2^64)");
  const std::string kind = a.value("--optimiser").value_or("ga");
  if (kind != "ga" && kind != "cmaes") return fail("--optimiser '" + kind + "' is not ga or cmaes");
  std::string error;
  const Result<std::string> params = optimiser_params(a, kind, &error);
  if (!params.ok()) return fail_diagnostics(params.errors());
  if (!error.empty()) return fail(error);

  store::CampaignInfo c;
  c.seed = *seed;
  c.optimiser_kind = kind;
  c.optimiser_params = params.value();
  if (const auto n = a.value("--try-generations")) {
    int generations = 0;
    if (!int_flag(a, "--try-generations", 1, 100000000, &generations, &error)) return fail(error);
    // The same flags with the tries' generation limit.
    ParsedArgs tries = a;
    tries.values["--generations"] = *n;
    const Result<std::string> try_params = optimiser_params(tries, kind, &error);
    if (!error.empty()) return fail(error);
    if (!try_params.ok()) return fail_diagnostics(try_params.errors());
    c.try_optimiser_params = try_params.value();
  }
  const auto morph = morph_optimiser(a, {kind, c.optimiser_params}, &error);
  if (!error.empty()) return fail(error);
  if (!morph.ok()) return fail_diagnostics(morph.errors());
  c.morph_optimiser = morph.value();
  if (!int_flag(a, "--max-tries", 1, 1000, &c.max_tries, &error) ||
      !int_flag(a, "--bridge-rounds", 0, 1000, &c.bridge_rounds, &error) ||
      !int_flag(a, "--min-rounds", 0, 100000, &c.min_rounds, &error) ||
      !int_flag(a, "--max-rounds", 0, 100000, &c.max_rounds, &error) || !double_flag(a, "--plateau", &c.plateau, &error))
    return fail(error);
  if (!(c.plateau >= 0 && c.plateau <= 1)) return fail("--plateau must be a fraction in [0, 1]");
  if (!double_flag(a, "--spot-check-fraction", &c.spot_check_fraction, &error)) return fail(error);
  if (!(c.spot_check_fraction >= 0 && c.spot_check_fraction <= 1))
    return fail("--spot-check-fraction must be from 0 to 1, got '" + *a.value("--spot-check-fraction") + "'");
  if (c.max_rounds < c.min_rounds) return fail("--max-rounds must be at least --min-rounds");

  std::string path;
  if (const auto m = a.value("--model")) {
    path = *m;
  } else {
    const auto candidates = model_candidates(executable_dir(), *a.value("--species"));
    const auto found = first_existing(candidates);
    if (!found) return fail("no model for species '" + *a.value("--species") + "'; looked for " + joined(candidates));
    path = *found;
  }
  auto model = load_model_file(path);
  if (!model.ok()) return fail_diagnostics(model.errors());
  const auto settings = run_settings(a, "strider campaign create");
  if (!settings.ok()) return fail(settings.errors().front().message);
  if (!settings.value().empty()) model = make_model_variant(model.value(), settings.value());
  if (!model.ok()) return fail_diagnostics(model.errors());
  const genome::GenomeLayout layout(model.value());
  const std::vector<opt::GeneBound>& bounds = layout.all_bounds();
  c.model_hash = model->content_hash;
  c.name = a.value("--name").value_or(model->name + " campaign");

  store::RunInfo first;
  first.name = c.name + " round 0 (try 1)";
  first.model_hash = c.model_hash;
  first.state = store::RunState::pending;
  first.seed = c.seed;
  first.ga_params = campaign::try_params(c);
  first.spot_check_fraction = c.spot_check_fraction;
  auto optimiser = opt::create_optimizer(kind, first.ga_params, bounds, c.seed);
  if (!optimiser.ok()) return fail_diagnostics(optimiser.errors());
  auto store = service::open_store(*a.value("--db"));
  if (!store.ok()) return fail_diagnostics(store.errors());
  if (auto put = service::wait(store.value()->put_model(model->content_hash, model->name, model->text)); !put.ok())
    return fail_diagnostics(put.errors());
  auto id = service::wait(store.value()->create_campaign(c, first, *optimiser.value()));
  if (!id.ok()) return fail_diagnostics(id.errors());
  std::printf("%lld\n", static_cast<long long>(id.value()));
  return 0;
}

void campaign_json(Json& j, const store::CampaignInfo& c, const std::vector<store::CampaignRound>& rounds) {
  j["campaign"] = c.id;
  j["top_speed_m_s"] = json_number(campaign::top_speed(rounds));
  write_campaign_settings(j, c);
}

int campaign_list(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db"}, {"--json", "--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db"}, kErrors)) return *stop;
  auto reader = service::open_reader(*a.value("--db"));
  if (!reader.ok()) return fail_diagnostics(reader.errors());
  auto all = reader.value()->campaigns();
  if (!all.ok()) return fail_diagnostics(all.errors());
  const bool json = a.has("--json");
  std::string out = json ? "" : "   id  name                          state      phase  rounds  top speed m/s\n";
  Json list = Json::array();
  for (const auto& c : all.value()) {
    auto rounds = reader.value()->campaign_rounds(c.id);
    if (!rounds.ok()) return fail_diagnostics(rounds.errors());
    if (json) {
      Json j = Json::object();
      campaign_json(j, c, rounds.value());
      j["rounds"] = rounds.value().size();
      list.push_back(std::move(j));
    } else {
      char line[512];
      std::snprintf(line, sizeof line, "%5lld  %-28s  %-9s  %5d  %6zu  %s\n", static_cast<long long>(c.id), c.name.c_str(),
                    std::string(store::to_string(c.state)).c_str(), c.phase, rounds.value().size(),
                    service::fmt(campaign::top_speed(rounds.value())).c_str());
      out += line;
    }
  }
  if (json) out = json_text(list) + "\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}

int campaign_status(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db", "--campaign"}, {"--json", "--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db", "--campaign"}, kErrors)) return *stop;
  const auto id = parse_id(*a.value("--campaign"));
  if (!id) return fail("--campaign '" + *a.value("--campaign") + "' is not a campaign id (a positive integer)");
  auto reader = service::open_reader(*a.value("--db"));
  if (!reader.ok()) return fail_diagnostics(reader.errors());
  auto c = reader.value()->campaign(*id);
  if (!c.ok()) return fail_diagnostics(c.errors());
  auto rounds = reader.value()->campaign_rounds(*id);
  if (!rounds.ok()) return fail_diagnostics(rounds.errors());
  // The bar lives in the campaign's model (`--good-quality-distance`).
  std::optional<CompiledModel> model;
  if (auto xml = reader.value()->model_xml(c.value().model_hash); xml.ok() && xml.value()) {
    if (auto m = load_model_text(*xml.value(), "model " + c.value().model_hash); m.ok()) model = std::move(m).value();
  }
  if (a.has("--json")) {
    Json j = Json::object();
    campaign_json(j, c.value(), rounds.value());
    if (model) j["good_quality_distance_m"] = json_number(model->evaluation.good_quality_distance_m);
    Json list = Json::array();
    for (std::size_t i = 0; i < rounds.value().size(); ++i) {
      const store::CampaignRound& r = rounds.value()[i];
      Json rj = Json::object();
      rj["round"] = r.round;
      rj["phase"] = r.phase;
      rj["bridging"] = campaign::bridging(rounds.value(), i);
      rj["run"] = r.run;
      rj["model_hash"] = r.model_hash;
      rj["best_speed_m_s"] = json_number(r.best_speed_m_s);
      rj["best_distance_m"] = json_number(r.best_distance_m);
      if (r.good_quality) rj["good_quality"] = *r.good_quality; else rj["good_quality"] = nullptr;
      list.push_back(std::move(rj));
    }
    j["rounds"] = std::move(list);
    std::printf("%s\n", json_text(j).c_str());
    return 0;
  }
  const store::CampaignInfo& ci = c.value();
  std::printf("campaign %lld  %s\nstate     %s, phase %d (%s)\n", static_cast<long long>(ci.id), ci.name.c_str(),
              std::string(store::to_string(ci.state)).c_str(), ci.phase,
              ci.phase == 1 ? "repeat until good quality" : "gait morphing");
  const std::string morph = ci.morph_optimiser ? "; morphing rounds: " + ci.morph_optimiser->kind + " (own parameters)" : "";
  const std::string bridge = ci.bridge_rounds > 0 ? ", bridging rounds " + std::to_string(ci.bridge_rounds) : "";
  std::printf("settings  %s, seed %llu, max tries %d%s%s, rounds %d-%d, plateau %.3g%s\n", ci.optimiser_kind.c_str(),
              static_cast<unsigned long long>(ci.seed), ci.max_tries,
              ci.try_optimiser_params ? " (own optimiser parameters)" : "", bridge.c_str(), ci.min_rounds,
              ci.max_rounds, ci.plateau, morph.c_str());
  if (model)
    std::printf("quality   good when: %s in %.3g s, still up at half the step\n",
                sim::describe_good_quality(*model).c_str(), model->world.time_limit_s);
  std::printf("top speed %s m/s\n", service::fmt(campaign::top_speed(rounds.value())).c_str());
  if (ci.outcome) std::printf("outcome   %s\n", ci.outcome->c_str());
  std::printf("round  phase    run  model         best m/s  distance m  good quality\n");
  for (std::size_t i = 0; i < rounds.value().size(); ++i) {
    const store::CampaignRound& r = rounds.value()[i];
    const std::string quality = r.good_quality ? (*r.good_quality ? "yes" : "no") : "(running)";
    std::printf("%5d  %5d  %5lld  %-12s  %8s  %10s  %s%s\n", r.round, r.phase, static_cast<long long>(r.run),
                r.model_hash.substr(0, 12).c_str(), service::fmt(r.best_speed_m_s).c_str(),
                service::fmt(r.best_distance_m).c_str(), quality.c_str(),
                campaign::bridging(rounds.value(), i) ? " (bridging)" : "");
  }
  return 0;
}

int campaign_set_state(const std::vector<std::string>& args, const std::string& verb) {
  const ParsedArgs a = parse_args(args, {{"--db", "--campaign"}, {"--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db", "--campaign"}, kErrors)) return *stop;
  const auto id = parse_id(*a.value("--campaign"));
  if (!id) return fail("--campaign '" + *a.value("--campaign") + "' is not a campaign id (a positive integer)");
  store::CampaignState current;
  {
    auto reader = service::open_reader(*a.value("--db"));
    if (!reader.ok()) return fail_diagnostics(reader.errors());
    auto c = reader.value()->campaign(*id);
    if (!c.ok()) return fail_diagnostics(c.errors());
    current = c.value().state;
  }
  using store::CampaignState;
  const CampaignState target = verb == "pause" ? CampaignState::paused
                               : verb == "resume" ? CampaignState::running
                                                  : CampaignState::cancelled;
  const std::string name = "campaign " + std::to_string(*id);
  if (current == target) {
    std::printf("%s is already %s\n", name.c_str(), std::string(store::to_string(target)).c_str());
    return 0;
  }
  const bool allowed = verb == "pause"    ? current == CampaignState::running
                       : verb == "resume" ? current == CampaignState::paused
                                          : current == CampaignState::running || current == CampaignState::paused;
  if (!allowed)
    return fail(name + " is " + std::string(store::to_string(current)) + "; only a " +
                (verb == "pause" ? "running" : verb == "resume" ? "paused" : "running or paused") + " campaign can be " +
                (verb == "pause" ? "paused" : verb == "resume" ? "resumed" : "cancelled"));
  auto store = service::open_store(*a.value("--db"));
  if (!store.ok()) return fail_diagnostics(store.errors());
  auto r = service::wait(store.value()->set_campaign_state(*id, target));
  if (!r.ok()) return fail_diagnostics(r.errors());
  std::printf("%s: %s -> %s\n", name.c_str(), std::string(store::to_string(current)).c_str(),
              std::string(store::to_string(target)).c_str());
  return 0;
}

// Store::extend_campaign, after checking what it needs, so that a refusal
// says why.
int campaign_extend(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db", "--campaign", "--max-tries", "--bridge-rounds"}, {"--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db", "--campaign"}, kErrors)) return *stop;
  if (!a.has("--max-tries") && !a.has("--bridge-rounds"))
    return fail(std::string("give --max-tries, --bridge-rounds or both\n") + kUsage);
  const auto id = parse_id(*a.value("--campaign"));
  if (!id) return fail("--campaign '" + *a.value("--campaign") + "' is not a campaign id (a positive integer)");
  const std::string name = "campaign " + std::to_string(*id);
  store::CampaignInfo before;
  std::vector<store::CampaignRound> rounds;
  {
    auto reader = service::open_reader(*a.value("--db"));
    if (!reader.ok()) return fail_diagnostics(reader.errors());
    auto c = reader.value()->campaign(*id);
    if (!c.ok()) return fail_diagnostics(c.errors());
    before = c.value();
    auto r = reader.value()->campaign_rounds(*id);
    if (!r.ok()) return fail_diagnostics(r.errors());
    rounds = std::move(r).value();
  }
  const bool ended_bridging = before.state == store::CampaignState::done && before.phase == 2 &&
                              !rounds.empty() && campaign::bridging(rounds, rounds.size() - 1) &&
                              !rounds.back().good_quality.value_or(false);
  if (ended_bridging && a.has("--max-tries"))
    return fail(name + " ended while bridging (phase 2, no good-quality gait); it can be given more bridging "
                "rounds, not more tries");
  if ((before.state != store::CampaignState::done || before.phase != 1) && !ended_bridging)
    return fail(name + " is " + std::string(store::to_string(before.state)) + " in phase " +
                std::to_string(before.phase) +
                "; only a campaign that ended without a good-quality gait (in phase 1, or while bridging) can be "
                "given more tries or bridging rounds");
  int max_tries = before.max_tries, bridge_rounds = before.bridge_rounds;
  std::string error;
  if (!int_flag(a, "--max-tries", 1, 1000, &max_tries, &error) ||
      !int_flag(a, "--bridge-rounds", 0, 1000, &bridge_rounds, &error))
    return fail(error);
  if (a.has("--max-tries") && max_tries <= before.max_tries)
    return fail("--max-tries " + std::to_string(max_tries) + ": " + name + " has had " +
                std::to_string(before.max_tries) + " tries; give more than that");
  if (a.has("--bridge-rounds") && bridge_rounds <= before.bridge_rounds)
    return fail("--bridge-rounds " + std::to_string(bridge_rounds) + ": " + name + " has " +
                std::to_string(before.bridge_rounds) + "; give more than that");
  auto store = service::open_store(*a.value("--db"));
  if (!store.ok()) return fail_diagnostics(store.errors());
  auto r = service::wait(store.value()->extend_campaign(*id, max_tries, bridge_rounds));
  if (!r.ok()) return fail_diagnostics(r.errors());
  if (r.value() == 0) return fail(name + " changed while this ran; see strider campaign status", 1);
  std::string changes;
  if (max_tries != before.max_tries)
    changes = "up to " + std::to_string(max_tries) + " tries (had " + std::to_string(before.max_tries) + ")";
  if (bridge_rounds != before.bridge_rounds)
    changes += (changes.empty() ? "" : ", ") + std::string("up to ") + std::to_string(bridge_rounds) +
               " bridging rounds (had " + std::to_string(before.bridge_rounds) + ")";
  std::printf("%s: %s; a running server plans its next round\n", name.c_str(), changes.c_str());
  return 0;
}

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  return static_cast<bool>(out);
}

// The gait's metrics re-simulated on its model (what a reader can check
// with strider simulate) and its half-step and bound checks.
void gait_json(Json& j, const CompiledModel& model, const std::vector<double>& genes) {
  const auto r = sim::evaluate(model, genes);
  if (!r.ok()) {
    j["resimulation_error"] = to_string(r.errors());
    return;
  }
  Json m = gait_metrics_json(r.value());
  add_json(m, check_gait(model, genes));
  j["resimulated"] = std::move(m);
}

int campaign_export(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db", "--campaign", "-o"}, {"--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db", "--campaign", "-o"}, kErrors)) return *stop;
  const auto id = parse_id(*a.value("--campaign"));
  if (!id) return fail("--campaign '" + *a.value("--campaign") + "' is not a campaign id (a positive integer)");
  auto reader = service::open_reader(*a.value("--db"));
  if (!reader.ok()) return fail_diagnostics(reader.errors());
  store::StoreReader& rd = *reader.value();
  auto c = rd.campaign(*id);
  if (!c.ok()) return fail_diagnostics(c.errors());
  auto rounds = rd.campaign_rounds(*id);
  if (!rounds.ok()) return fail_diagnostics(rounds.errors());
  const std::string dir = *a.value("-o");
  std::error_code ec;
  std::filesystem::create_directories(dir + "/rounds", ec);
  if (ec) return fail("cannot create '" + dir + "/rounds': " + ec.message());

  Json j = Json::object();
  campaign_json(j, c.value(), rounds.value());
  Json list = Json::array();
  const auto run_best = [&rd](std::int64_t run) { return rd.best_genome(run); };
  long long evaluations = 0;
  double wall_s = 0;
  std::map<std::string, int> fingerprints;
  auto times = rd.db().prepare("SELECT created_ms, updated_ms, evaluations FROM runs WHERE id = ?1");
  auto clients = rd.db().prepare(
      "SELECT DISTINCT c.build_fingerprint FROM individuals i JOIN clients c ON c.id = i.evaluated_by WHERE i.run = ?1");
  if (!times.ok() || !clients.ok()) return fail_diagnostics(times.ok() ? clients.errors() : times.errors());
  for (std::size_t k = 0; k < rounds.value().size(); ++k) {
    const store::CampaignRound& r = rounds.value()[k];
    // An imported round has no run here: its seed follows the campaign's
    // rule and its best and costs are kept with the round.
    store::RunInfo info;
    info.seed = c.value().seed + campaign::kRoundSeedStride * static_cast<std::uint64_t>(r.round);
    info.optimiser_kind = campaign::round_optimiser(c.value(), r.phase).kind;
    if (r.run != 0) {
      auto i = rd.run_info(r.run);
      if (!i.ok()) return fail_diagnostics(i.errors());
      info = i.value();
    }
    auto xml = rd.model_xml(r.model_hash);
    if (!xml.ok()) return fail_diagnostics(xml.errors());
    if (!xml.value()) return fail("round " + std::to_string(r.round) + "'s model " + r.model_hash + " is not stored");
    const auto model = load_model_text(*xml.value(), "model " + r.model_hash);
    if (!model.ok()) return fail_diagnostics(model.errors());
    Json rj = Json::object();
    rj["round"] = r.round;
    rj["phase"] = r.phase;
    rj["bridging"] = campaign::bridging(rounds.value(), k);
    rj["run"] = r.run;
    rj["seed"] = static_cast<long long>(info.seed);
    rj["optimiser"] = info.optimiser_kind;
    rj["model_hash"] = r.model_hash;
    rj["dt_s"] = json_number(model.value().world.dt_s);
    rj["explicit_start_state"] = model.value().start_state.has_value();
    std::optional<double> round_wall_s = r.wall_s;
    std::optional<std::int64_t> round_evaluations = r.evaluations;
    times.value().reset();
    times.value().bind(1, r.run);
    if (auto row = times.value().step(); r.run != 0 && row.ok() && row.value()) {
      round_wall_s = static_cast<double>(times.value().column_int64(1) - times.value().column_int64(0)) / 1000.0;
      round_evaluations = times.value().column_int64(2);
    }
    if (round_wall_s) {
      rj["wall_s"] = json_number(*round_wall_s);
      wall_s += *round_wall_s;
    }
    if (round_evaluations) {
      rj["evaluations"] = *round_evaluations;
      evaluations += *round_evaluations;
    }
    clients.value().reset();
    clients.value().bind(1, r.run);
    while (true) {
      auto row = clients.value().step();
      if (!row.ok() || !row.value()) break;
      ++fingerprints[clients.value().column_text(0)];
    }
    if (r.good_quality) rj["good_quality"] = *r.good_quality; else rj["good_quality"] = nullptr;
    rj["best_speed_m_s"] = json_number(r.best_speed_m_s);
    const std::string stem = dir + "/rounds/round-" + (r.round < 10 ? "0" : "") + std::to_string(r.round);
    if (!write_file(stem + ".xml", *xml.value())) return fail("cannot write " + stem + ".xml");
    auto best = campaign::round_best(r, run_best);
    if (!best.ok()) return fail_diagnostics(best.errors());
    if (best.value()) {
      rj["best_fitness"] = json_number(best.value()->fitness);
      rj["best_status"] = best.value()->status;
      rj["best_genome"] = best.value()->genes;
      gait_json(rj, model.value(), best.value()->genes);
      const genome::GenomeLayout layout(model.value());
      if (!write_file(stem + ".genome", genome::format_genome(layout, best.value()->genes)))
        return fail("cannot write " + stem + ".genome");
    }
    list.push_back(std::move(rj));
  }
  j["rounds"] = std::move(list);
  j["evaluations"] = evaluations;
  j["wall_s"] = json_number(wall_s);
  Json builds = Json::array();
  for (const auto& [f, n] : fingerprints) builds.push_back(Json{{"build_fingerprint", f}, {"rounds", n}});
  j["client_builds"] = std::move(builds);
  if (const auto top = campaign::top_round(rounds.value())) {
    const store::CampaignRound& r = rounds.value()[*top];
    j["top_round"] = r.round;
    const auto xml = rd.model_xml(r.model_hash);
    const auto model = load_model_text(*xml.value(), "model " + r.model_hash);
    const auto best = campaign::round_best(r, run_best);
    if (!model.ok() || !best.ok() || !best.value()) return fail("the top round's model or best cannot be read");
    std::map<std::string, int> provenance{{"SOURCED", 0}, {"DERIVED", 0}, {"PLACEHOLDER", 0}};
    for (const auto& p : model.value().provenance) ++provenance[p.status];
    Json pj = Json::object();
    for (const auto& [status, count] : provenance) pj[status] = count;
    j["top_model_provenance"] = std::move(pj);
    sim::EvaluationOptions o;
    o.kinematics_interval_s = 0.01;
    const auto run = sim::evaluate(model.value(), best.value()->genes, o);
    if (!run.ok()) return fail_diagnostics(run.errors());
    const genome::GenomeLayout layout(model.value());
    if (!write_file(dir + "/top.xml", *xml.value()) ||
        !write_file(dir + "/top.genome", genome::format_genome(layout, best.value()->genes)) ||
        !write_file(dir + "/top-kinematics.csv", sim::kinematics_csv(run.value().kinematics)))
      return fail("cannot write the top round's files in " + dir);
  } else {
    j["top_round"] = nullptr;
  }
  if (!write_file(dir + "/campaign.json", json_text(j) + "\n")) return fail("cannot write " + dir + "/campaign.json");
  std::printf("campaign %lld exported to %s: %zu rounds, %lld evaluations, top speed %s m/s\n",
              static_cast<long long>(*id), dir.c_str(), rounds.value().size(), evaluations,
              service::fmt(campaign::top_speed(rounds.value())).c_str());
  return 0;
}

// A branch of a record (import --rounds N, --morph-FLAG): the campaign as it
// stood once its first N rounds were done, running again, optionally with
// new morphing-round settings. Those may only be given while every kept round
// is a try (phase 1), so that no kept round was made by the settings they
// replace: the branch is then the campaign created with them, whose tries
// ran on the record's build.
std::optional<std::string> branch(const ParsedArgs& a, CampaignRecord& r) {
  std::string error;
  if (const auto n = a.value("--rounds")) {
    int keep = 0;
    if (!int_flag(a, "--rounds", 1, 1000000, &keep, &error)) return error;
    if (static_cast<std::size_t>(keep) > r.rounds.size())
      return "--rounds " + *n + ": the record has " + std::to_string(r.rounds.size()) + " completed round(s)";
    r.rounds.resize(static_cast<std::size_t>(keep));
    r.models.resize(static_cast<std::size_t>(keep));  // one per round, in order
    r.info.state = store::CampaignState::running;
    r.info.outcome.reset();
    r.info.phase = r.rounds.back().phase;
  }
  const auto morph = morph_optimiser(a, campaign::round_optimiser(r.info, 2), &error);
  if (!error.empty()) return error;
  if (!morph.ok()) return morph.errors().front().message;
  if (morph.value()) {
    for (const store::CampaignRound& round : r.rounds)
      if (round.phase != 1)
        return "--morph- flags: the record's round " + std::to_string(round.round) +
               " is a morphing round, made with the settings they would replace; keep only its tries with --rounds " +
               std::to_string(round.round);
    r.info.morph_optimiser = morph.value();
  }
  if (const auto name = a.value("--name")) r.info.name = *name;
  return std::nullopt;
}

int campaign_import(const std::vector<std::string>& args) {
  if (args.size() < 2 || args[1].rfind("--", 0) == 0) return fail(std::string("import needs the record's directory first\n") + kUsage);
  const std::string dir = args[1];
  std::vector<std::string> rest{args[0]};
  rest.insert(rest.end(), args.begin() + 2, args.end());
  FlagSpec flags{{"--db", "--rounds", "--name"}, {"--help"}};
  for (const std::string& f : kOptimiserFlags) flags.with_value.insert(morph_twin(f));
  const ParsedArgs a = parse_args(rest, flags);
  if (auto stop = check_usage(a, kUsage, {"--db"}, kErrors)) return *stop;
  auto record = read_campaign_record(dir);
  if (!record.ok()) return fail_diagnostics(record.errors());
  CampaignRecord& r = record.value();
  if (const auto problem = branch(a, r)) return fail(*problem);
  auto store = service::open_store(*a.value("--db"));
  if (!store.ok()) return fail_diagnostics(store.errors());
  auto id = service::wait(store.value()->import_campaign(r.info, r.rounds, r.models));
  if (!id.ok()) return fail_diagnostics(id.errors());
  std::printf("%lld\n", static_cast<long long>(id.value()));
  std::fprintf(stderr, "strider campaign: imported '%s' with %zu completed round(s); %s\n", r.info.name.c_str(),
               r.rounds.size(),
               r.info.state == store::CampaignState::running ? "a running server continues from the last one"
                                                             : "it had ended");
  return 0;
}

int run(const std::vector<std::string>& args) {
  const auto set_state = [](const char* state) {
    return [state](const std::vector<std::string>& rest) { return campaign_set_state(rest, state); };
  };
  return run_action(args, kUsage,
                    {{"create", campaign_create},
                     {"list", campaign_list},
                     {"status", campaign_status},
                     {"pause", set_state("pause")},
                     {"resume", set_state("resume")},
                     {"cancel", set_state("cancel")},
                     {"extend", campaign_extend},
                     {"export", campaign_export},
                     {"import", campaign_import}},
                    kErrors);
}

const bool kRegistered = register_command(
    {"campaign", "the method's repeat-and-morph procedure for one species, run by the server", &run});

}  // namespace
}  // namespace strider::cli
