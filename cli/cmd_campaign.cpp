// strider campaign create | list | status | pause | resume | cancel: the
// method's whole procedure (repeat until good quality, then gait morphing)
// as one job the server runs round after round (docs/campaigns.md).
#include <cstdio>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_registry.hpp"
#include "cli/install_paths.hpp"
#include "cli/json_writer.hpp"
#include "cli/optimiser_flags.hpp"
#include "cli/run_settings.hpp"
#include "cli/service_db.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "server/opt/optimizer_factory.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage =
    "usage: strider campaign create --db FILE (--species NAME | --model FILE) [--seed S] [--name NAME]\n"
    "                               [--optimiser ga|cmaes] [--population N] [--generations N]\n"
    "                               [--max-tries 5] [--min-rounds 20] [--max-rounds 100] [--plateau 0.01]\n"
    "                               [--dt S] [--robust E] [--step-robust] [--fall-penalty F]\n"
    "                               (and the optimiser flags of strider run create)\n"
    "       strider campaign list --db FILE [--json]\n"
    "       strider campaign status --db FILE --campaign ID [--json]\n"
    "       strider campaign pause|resume|cancel --db FILE --campaign ID\n"
    "  create  stores the model and the campaign with its first run; prints the campaign id.\n"
    "          Phase 1: independent runs (seed S, S + 7919, ...) until one's best is good\n"
    "          quality (no fall, >= 15 m), at most --max-tries; phase 2: each round starts\n"
    "          from the last good-quality best's end-of-cycle state (gait morphing), until\n"
    "          at least --min-rounds rounds and the top speed gained < --plateau (fraction)\n"
    "          over the last 3 rounds, or --max-rounds. A running server runs the rounds.\n"
    "  list    one line per campaign: id, name, state, phase, rounds, top speed\n"
    "  status  the campaign and every round: run, phase, model, best speed and distance\n"
    "  pause, resume, cancel  the campaign together with the run of its open round\n";

int fail(const std::string& message) {
  std::fprintf(stderr, "strider campaign: %s\n", message.c_str());
  return 2;
}

int fail_diagnostics(const Diagnostics& errors) {
  service::print_errors("campaign", errors);
  return 1;
}

std::optional<long long> parse_id(const std::string& text) {
  const auto id = service::parse_run_id(text);  // the same rule: a positive integer
  return id ? std::optional<long long>(*id) : std::nullopt;
}

int campaign_create(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(
      args, {{"--db", "--species", "--model", "--seed", "--name", "--optimiser", "--population", "--generations",
              "--elite", "--tournament", "--crossover", "--mutation-probability", "--mutation-sigma",
              "--stall-generations", "--sigma0", "--restarts", "--max-tries", "--min-rounds", "--max-rounds",
              "--plateau", "--dt", "--robust", "--fall-penalty"},
             {"--help", "--step-robust"}});
  if (auto stop = service::check_usage(a, kUsage, {"--db"}, fail)) return *stop;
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
  if (!int_flag(a, "--max-tries", 1, 1000, &c.max_tries, &error) ||
      !int_flag(a, "--min-rounds", 0, 100000, &c.min_rounds, &error) ||
      !int_flag(a, "--max-rounds", 0, 100000, &c.max_rounds, &error) || !double_flag(a, "--plateau", &c.plateau, &error))
    return fail(error);
  if (!(c.plateau >= 0 && c.plateau <= 1)) return fail("--plateau must be a fraction in [0, 1]");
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
  std::vector<opt::GeneBound> bounds;
  for (const auto& b : layout.all_bounds()) bounds.push_back({b.lo, b.hi});
  c.model_hash = model->content_hash;
  c.name = a.value("--name").value_or(model->name + " campaign");

  store::RunInfo first;
  first.name = c.name + " round 0 (try 1)";
  first.model_hash = c.model_hash;
  first.state = store::RunState::pending;
  first.seed = c.seed;
  first.ga_params = c.optimiser_params;
  auto optimiser = opt::create_optimizer(kind, c.optimiser_params, bounds, c.seed);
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

// The top speed of a campaign's good-quality rounds, if any.
std::optional<double> top_speed(const std::vector<store::CampaignRound>& rounds) {
  std::optional<double> top;
  for (const auto& r : rounds)
    if (r.good_quality.value_or(false) && r.best_speed_m_s) top = std::max(top.value_or(*r.best_speed_m_s), *r.best_speed_m_s);
  return top;
}

void campaign_json(JsonWriter& j, const store::CampaignInfo& c, const std::vector<store::CampaignRound>& rounds) {
  j.integer("campaign", c.id);
  j.string("name", c.name);
  j.string("state", std::string(store::to_string(c.state)));
  j.integer("phase", c.phase);
  service::json_optional(j, "top_speed_m_s", top_speed(rounds));
  if (c.outcome) j.string("outcome", *c.outcome); else j.null("outcome");
  j.string("model_hash", c.model_hash);
  j.integer("seed", static_cast<long long>(c.seed));
  j.string("optimiser", c.optimiser_kind);
}

int campaign_list(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db"}, {"--json", "--help"}});
  if (auto stop = service::check_usage(a, kUsage, {"--db"}, fail)) return *stop;
  auto reader = service::open_reader(*a.value("--db"));
  if (!reader.ok()) return fail_diagnostics(reader.errors());
  auto all = reader.value()->campaigns();
  if (!all.ok()) return fail_diagnostics(all.errors());
  const bool json = a.has("--json");
  std::string out = json ? "[" : "   id  name                          state      phase  rounds  top speed m/s\n";
  bool first = true;
  for (const auto& c : all.value()) {
    auto rounds = reader.value()->campaign_rounds(c.id);
    if (!rounds.ok()) return fail_diagnostics(rounds.errors());
    if (json) {
      JsonWriter j;
      campaign_json(j, c, rounds.value());
      j.integer("rounds", static_cast<long long>(rounds.value().size()));
      out += (first ? "" : ",") + j.str();
    } else {
      char line[512];
      std::snprintf(line, sizeof line, "%5lld  %-28s  %-9s  %5d  %6zu  %s\n", static_cast<long long>(c.id), c.name.c_str(),
                    std::string(store::to_string(c.state)).c_str(), c.phase, rounds.value().size(),
                    service::fmt(top_speed(rounds.value())).c_str());
      out += line;
    }
    first = false;
  }
  if (json) out += "]\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}

int campaign_status(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db", "--campaign"}, {"--json", "--help"}});
  if (auto stop = service::check_usage(a, kUsage, {"--db", "--campaign"}, fail)) return *stop;
  const auto id = parse_id(*a.value("--campaign"));
  if (!id) return fail("--campaign '" + *a.value("--campaign") + "' is not a campaign id (a positive integer)");
  auto reader = service::open_reader(*a.value("--db"));
  if (!reader.ok()) return fail_diagnostics(reader.errors());
  auto c = reader.value()->campaign(*id);
  if (!c.ok()) return fail_diagnostics(c.errors());
  auto rounds = reader.value()->campaign_rounds(*id);
  if (!rounds.ok()) return fail_diagnostics(rounds.errors());
  if (a.has("--json")) {
    JsonWriter j;
    campaign_json(j, c.value(), rounds.value());
    std::string list = "[";
    for (const auto& r : rounds.value()) {
      JsonWriter rj;
      rj.integer("round", r.round);
      rj.integer("phase", r.phase);
      rj.integer("run", r.run);
      rj.string("model_hash", r.model_hash);
      service::json_optional(rj, "best_speed_m_s", r.best_speed_m_s);
      service::json_optional(rj, "best_distance_m", r.best_distance_m);
      if (r.good_quality) rj.boolean("good_quality", *r.good_quality); else rj.null("good_quality");
      list += (list.size() > 1 ? "," : "") + rj.str();
    }
    j.raw("rounds", list + "]");
    std::printf("%s\n", j.str().c_str());
    return 0;
  }
  const store::CampaignInfo& ci = c.value();
  std::printf("campaign %lld  %s\nstate     %s, phase %d (%s)\n", static_cast<long long>(ci.id), ci.name.c_str(),
              std::string(store::to_string(ci.state)).c_str(), ci.phase,
              ci.phase == 1 ? "repeat until good quality" : "gait morphing");
  std::printf("settings  %s, seed %llu, max tries %d, rounds %d-%d, plateau %.3g\n", ci.optimiser_kind.c_str(),
              static_cast<unsigned long long>(ci.seed), ci.max_tries, ci.min_rounds, ci.max_rounds, ci.plateau);
  std::printf("top speed %s m/s\n", service::fmt(top_speed(rounds.value())).c_str());
  if (ci.outcome) std::printf("outcome   %s\n", ci.outcome->c_str());
  std::printf("round  phase    run  model         best m/s  distance m  good quality\n");
  for (const auto& r : rounds.value())
    std::printf("%5d  %5d  %5lld  %-12s  %8s  %10s  %s\n", r.round, r.phase, static_cast<long long>(r.run),
                r.model_hash.substr(0, 12).c_str(), service::fmt(r.best_speed_m_s).c_str(),
                service::fmt(r.best_distance_m).c_str(),
                r.good_quality ? (*r.good_quality ? "yes" : "no") : "(running)");
  return 0;
}

int campaign_set_state(const std::vector<std::string>& args, const std::string& verb) {
  const ParsedArgs a = parse_args(args, {{"--db", "--campaign"}, {"--help"}});
  if (auto stop = service::check_usage(a, kUsage, {"--db", "--campaign"}, fail)) return *stop;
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

int run(const std::vector<std::string>& args) {
  if (args.size() < 2 || args[1] == "--help" || args[1] == "-h") {
    std::fputs(kUsage, args.size() < 2 ? stderr : stdout);
    return args.size() < 2 ? 2 : 0;
  }
  // args[1] is the action; drop "campaign" so the action's flags start at [1].
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  const std::string& action = args[1];
  if (action == "create") return campaign_create(rest);
  if (action == "list") return campaign_list(rest);
  if (action == "status") return campaign_status(rest);
  if (action == "pause" || action == "resume" || action == "cancel") return campaign_set_state(rest, action);
  return fail("unknown action '" + action + "' (create, list, status, pause, resume, cancel)\n" + kUsage);
}

const bool kRegistered = register_command(
    {"campaign", "the method's repeat-and-morph procedure for one species, run by the server", &run});

}  // namespace
}  // namespace strider::cli
