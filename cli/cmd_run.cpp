// strider run create | list | pause | resume | cancel: runs in the
// server's database, through the store API (the server picks changes up).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_actions.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/json_output.hpp"
#include "cli/optimiser_flags.hpp"
#include "cli/run_settings.hpp"
#include "cli/service_db.hpp"
#include "common/core/sha256.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/objective/synthetic_objective.hpp"
#include "server/opt/cmaes_params.hpp"
#include "server/opt/ga_params.hpp"
#include "server/opt/optimizer_factory.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage =
    "usage: strider run create --db FILE (--model FILE | --objective NAME) --seed S\n"
    "                          [--optimiser ga|cmaes] [--population N] [--generations N]\n"
    "                          [--name NAME] [--from RUN] [--dt S] [--robust E] [--step-robust]\n"
    "                          [--fall-penalty F] [--good-quality-distance M] [--spot-check-fraction F]\n"
    "                          GA: [--elite K] [--tournament K] [--crossover uniform|blend]\n"
    "                              [--mutation-probability P] [--mutation-sigma F] [--stall-generations G]\n"
    "                          CMA-ES: [--sigma0 F] [--restarts R]\n"
    "       strider run list --db FILE [--json]\n"
    "       strider run pause|resume|cancel --db FILE --run ID\n"
    "  create  stores the model and a new run (state running); prints its id\n"
    "          --optimiser ga (default): population 1000, generations 1000, elite 2, tournament 3,\n"
    "          uniform crossover, mutation probability 0.05 and sigma 0.1 x gene range,\n"
    "          stop when the best improved < 0.1 % over 50 generations (0 disables)\n"
    "          --optimiser cmaes: population 4 + floor(3 ln genes) (16 for 61 genes), generations\n"
    "          1000 over all restarts, initial step --sigma0 0.3 x gene range, up to --restarts 9\n"
    "          IPOP restarts, each doubling the population (docs/optimiser.md)\n"
    "  --dt S, --robust E, --step-robust  the run's evaluation settings: search step (default the\n"
    "          model's), fitness = worst over start speeds x(1-E), x1, x(1+E), and/or worst at the\n"
    "          step and half the step; --fall-penalty F: a fall scores its distance minus F x start\n"
    "          speed x time limit; --good-quality-distance M: a best that stays up is good quality\n"
    "          from M metres on (default the model's, the method's 15 m); written into a variant\n"
    "          of the model the run then uses\n"
    "  --spot-check-fraction F  share of a trusted client's results another client re-evaluates\n"
    "          (default 0.03; every result of a new or disputed client; 0 disables spot checks)\n"
    "  --from RUN  generation 0 starts from RUN's last completed generation, best first\n"
    "          (GA: all of it, up to the population; CMA-ES: its best is the first mean and\n"
    "          individual 0; genes clamped into this model's bounds)\n"
    "  list    one line per run: id, name, species, state, generation/max, evaluations, best, optimiser\n"
    "  pause   the server stops handing out the run's work (leases out are still accepted)\n"
    "  resume  a paused run becomes running again\n"
    "  cancel  the run ends for good (its results stay in the database)\n";

constexpr CommandErrors kErrors{"run"};
int fail(const std::string& message, int status = 2) { return kErrors.fail(message, status); }

int fail_diagnostics(const Diagnostics& errors) { return kErrors.fail_diagnostics(errors); }

int run_create(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(
      args, {{"--db", "--model", "--objective", "--population", "--generations", "--seed", "--name", "--from", "--elite",
              "--tournament", "--crossover", "--mutation-probability", "--mutation-sigma", "--stall-generations",
              "--optimiser", "--sigma0", "--restarts", "--dt", "--robust", "--fall-penalty", "--good-quality-distance",
              "--spot-check-fraction"},
             {"--help", "--step-robust"}});
  if (auto stop = check_usage(a, kUsage, {"--db"}, kErrors)) return *stop;
  if (a.has("--model") == a.has("--objective"))
    return fail(std::string("give exactly one of --model and --objective\n") + kUsage);
  if (!a.has("--seed")) return fail(std::string("--seed is required\n") + kUsage);
  const auto seed = parse_u64(*a.value("--seed"));
  if (!seed) return fail("--seed '" + *a.value("--seed") + "' is not a seed (a non-negative integer below 2^64)");
  const std::string kind = a.value("--optimiser").value_or("ga");
  if (kind != "ga" && kind != "cmaes") return fail("--optimiser '" + kind + "' is not ga or cmaes");

  std::string error;
  const Result<std::string> params_text = optimiser_params(a, kind, &error);
  if (!params_text.ok()) return fail_diagnostics(params_text.errors());
  if (!error.empty()) return fail(error);
  // How many genomes --from may seed generation 0 with.
  std::size_t initial_wanted = 1;
  if (kind == "ga")
    initial_wanted = static_cast<std::size_t>(opt::GaParams::from_text(params_text.value()).value().population_size);

  // The species: a model file (validated) or a synthetic objective.
  store::RunInfo info;
  info.seed = *seed;
  info.ga_params = params_text.value();
  if (!double_flag(a, "--spot-check-fraction", &info.spot_check_fraction, &error)) return fail(error);
  if (!(info.spot_check_fraction >= 0 && info.spot_check_fraction <= 1))
    return fail("--spot-check-fraction must be from 0 to 1, got '" + *a.value("--spot-check-fraction") + "'");
  std::string model_hash, model_name, model_text;
  std::vector<opt::GeneBound> bounds;
  const auto settings = run_settings(a, "strider run create");
  if (!settings.ok()) return fail(settings.errors().front().message);
  if (a.has("--objective") && !settings.value().empty())
    return fail("--dt, --robust and --step-robust set how a model is simulated; a synthetic objective has none");
  if (const auto path = a.value("--model")) {
    auto model = load_model_file(*path);
    if (!model.ok()) return fail_diagnostics(model.errors());
    if (!settings.value().empty()) model = make_model_variant(model.value(), settings.value());
    if (!model.ok()) return fail_diagnostics(model.errors());
    bounds = genome::GenomeLayout(model.value()).all_bounds();
    model_hash = model->content_hash;
    model_name = model->name;
    model_text = model->text;
    info.model_hash = model_hash;
  } else {
    const std::string name = *a.value("--objective");
    const auto objective = opt::SyntheticObjective::by_name(name);
    if (!objective.ok()) return fail_diagnostics(objective.errors());
    bounds = opt::synthetic_genome_bounds();
    model_text = "objective:" + name;
    model_hash = sha256_hex(model_text);
    model_name = name;
    info.objective = name;
  }
  info.name = a.value("--name").value_or(model_name);

  std::vector<std::vector<double>> initial;
  if (const auto from = a.value("--from")) {
    const auto parent_id = service::parse_run_id(*from);
    if (!parent_id) return fail("--from '" + *from + "' is not a run id (a positive integer)");
    auto reader = service::open_reader(*a.value("--db"));
    if (!reader.ok()) return fail_diagnostics(reader.errors());
    auto parent = service::find_run(*reader.value(), *parent_id);
    if (!parent.ok()) return fail_diagnostics(parent.errors());
    int generation = 0;
    auto genomes = service::last_completed_generation(*reader.value(), *parent_id, &generation);
    if (!genomes.ok()) return fail_diagnostics(genomes.errors());
    if (genomes.value().empty())
      return fail("--from run " + *from + " has no completed generation yet");
    const std::size_t genes = genomes.value().front().second.size();
    if (genes != bounds.size())
      return fail("--from run " + *from + " has genomes of " + std::to_string(genes) + " genes; " +
                  (info.objective ? "objective '" + *info.objective + "'" : "model '" + model_name + "'") +
                  " needs " + std::to_string(bounds.size()));
    for (auto& [fitness, g] : genomes.value()) {
      if (initial.size() == initial_wanted) break;
      for (std::size_t i = 0; i < g.size(); ++i) g[i] = std::clamp(g[i], bounds[i].lo, bounds[i].hi);
      initial.push_back(std::move(g));
    }
    info.parent_run = *parent_id;
  }

  auto optimiser = opt::create_optimizer(kind, params_text.value(), bounds, *seed, initial);
  if (!optimiser.ok()) return fail_diagnostics(optimiser.errors());

  auto store = service::open_store(*a.value("--db"));
  if (!store.ok()) return fail_diagnostics(store.errors());
  if (auto put = service::wait(store.value()->put_model(model_hash, model_name, model_text)); !put.ok())
    return fail_diagnostics(put.errors());
  auto id = service::wait(store.value()->create_run(info, *optimiser.value()));
  if (!id.ok()) return fail_diagnostics(id.errors());
  std::printf("%lld\n", static_cast<long long>(id.value()));
  return 0;
}

int run_list(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db"}, {"--json", "--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db"}, kErrors)) return *stop;
  auto reader = service::open_reader(*a.value("--db"));
  if (!reader.ok()) return fail_diagnostics(reader.errors());
  auto runs = service::list_runs(*reader.value());
  if (!runs.ok()) return fail_diagnostics(runs.errors());
  const bool json = a.has("--json");
  std::string out = json ? "" : "   id  name                  species           state       generation   evaluations  best          optimiser\n";
  Json list = Json::array();
  for (const service::RunRow& r : runs.value()) {
    auto s = reader.value()->run_status(r.id);
    if (!s.ok()) return fail_diagnostics(s.errors());
    const store::RunStatus& st = s.value();
    if (json) {
      Json j = Json::object();
      j["run"] = r.id;
      j["name"] = r.name;
      j["species"] = r.species;
      j["species_key"] = r.species_key;
      j["state"] = std::string(store::to_string(st.state));
      j["generation"] = st.generation;
      j["optimiser"] = r.optimiser_kind;
      j["max_generations"] = r.max_generations;
      j["population"] = st.population;  // the current generation's (CMA-ES restarts change it)
      j["evaluations"] = st.evaluations;
      j["best_fitness"] = json_number(st.best_fitness);
      j["seed"] = static_cast<long long>(r.seed);
      if (r.parent_run) j["parent_run"] = *r.parent_run; else j["parent_run"] = nullptr;
      list.push_back(std::move(j));
    } else {
      char line[512];
      const std::string gen = std::to_string(st.generation) + "/" + std::to_string(r.max_generations);
      std::snprintf(line, sizeof line, "%5lld  %-20s  %-16s  %-10s  %11s  %12lld  %-12s  %s\n",
                    static_cast<long long>(r.id), r.name.c_str(), r.species.c_str(),
                    std::string(store::to_string(st.state)).c_str(), gen.c_str(),
                    static_cast<long long>(st.evaluations), service::fmt(st.best_fitness).c_str(),
                    r.optimiser_kind.c_str());
      out += line;
    }
  }
  if (json) out = json_text(list) + "\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}

// pause / resume / cancel: the allowed transitions only.
int run_set_state(const std::vector<std::string>& args, const std::string& verb) {
  const ParsedArgs a = parse_args(args, {{"--db", "--run"}, {"--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db", "--run"}, kErrors)) return *stop;
  const auto id = service::parse_run_id(*a.value("--run"));
  if (!id) return fail("--run '" + *a.value("--run") + "' is not a run id (a positive integer)");
  store::RunState current;
  {
    auto reader = service::open_reader(*a.value("--db"));
    if (!reader.ok()) return fail_diagnostics(reader.errors());
    auto run = service::find_run(*reader.value(), *id);
    if (!run.ok()) return fail_diagnostics(run.errors());
    current = run.value().state;
  }
  using store::RunState;
  RunState target = RunState::paused;
  bool allowed = false;
  std::string need;
  if (verb == "pause") {
    target = RunState::paused;
    allowed = current == RunState::running || current == RunState::pending;
    need = "only a running or pending run can be paused";
  } else if (verb == "resume") {
    target = RunState::running;
    allowed = current == RunState::paused;
    need = "only a paused run can be resumed";
  } else {
    target = RunState::cancelled;
    allowed = current != RunState::done && current != RunState::cancelled;
    need = "a done or cancelled run cannot be cancelled";
  }
  const std::string run_name = "run " + std::to_string(*id);
  if (current == target) {
    std::printf("%s is already %s\n", run_name.c_str(), std::string(store::to_string(target)).c_str());
    return 0;
  }
  if (!allowed)
    return fail(run_name + " is " + std::string(store::to_string(current)) + "; " + need);
  auto store = service::open_store(*a.value("--db"));
  if (!store.ok()) return fail_diagnostics(store.errors());
  auto r = service::wait(store.value()->set_run_state(*id, target));
  if (!r.ok()) return fail_diagnostics(r.errors());
  std::printf("%s: %s -> %s\n", run_name.c_str(), std::string(store::to_string(current)).c_str(),
              std::string(store::to_string(target)).c_str());
  return 0;
}

int run(const std::vector<std::string>& args) {
  const auto set_state = [](const char* state) {
    return [state](const std::vector<std::string>& rest) { return run_set_state(rest, state); };
  };
  return run_action(args, kUsage,
                    {{"create", run_create},
                     {"list", run_list},
                     {"pause", set_state("pause")},
                     {"resume", set_state("resume")},
                     {"cancel", set_state("cancel")}},
                    kErrors);
}

const bool kRegistered = register_command(
    {"run", "create, list, pause, resume or cancel optimisation runs in a server database", &run});

}  // namespace
}  // namespace strider::cli
