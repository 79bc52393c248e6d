// strider status: progress of every run in a server database, with the
// running server's live figures (clients, evaluations/s, leases) from its
// heartbeat row; a heartbeat older than 5 s means no server is running.
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/gait_check.hpp"
#include "cli/json_output.hpp"
#include "cli/service_db.hpp"
#include "server/campaign/campaign_plan.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage =
    "usage: strider status --db FILE [--json]\n"
    "  per run: state, generation, evaluations, best fitness (over the run), mean fitness\n"
    "  (of the last completed generation), evaluations/s, clients, leases outstanding, optimiser.\n"
    "  Live figures come from the server's heartbeat; if it is older than 5 s the server\n"
    "  is shown as not running (0 evaluations/s, 0 clients, 0 leases).\n"
    "  --json  a list of objects, one per run\n";

constexpr CommandErrors kErrors{"status"};

int run(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db"}, {"--json", "--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db"}, kErrors)) return *stop;
  auto reader = service::open_reader(*a.value("--db"));
  if (!reader.ok()) return kErrors.fail_diagnostics(reader.errors());
  auto live = service::live_view(*reader.value(), service::now_ms());
  auto runs = live.ok() ? service::list_runs(*reader.value()) : Result<std::vector<service::RunRow>>(live.errors());
  if (!runs.ok()) return kErrors.fail_diagnostics(runs.errors());
  const service::LiveView& lv = live.value();
  const bool json = a.has("--json");
  const long long clients_connected = lv.server_running ? lv.heartbeat->clients_connected : 0;
  std::string out;
  if (!json) {
    if (lv.server_running)
      out += "server: running, pid " + std::to_string(lv.heartbeat->pid) + ", listening on " + lv.heartbeat->listen +
             ", " + std::to_string(clients_connected) + " client(s) connected\n";
    else if (lv.heartbeat)
      out += "server: not running (last heartbeat " + std::to_string(lv.age_ms / 1000) + " s ago)\n";
    else
      out += "server: not running (no server has used this database)\n";
    out += "   id  name                  state       generation     done/pop   evaluations  best          mean"
           "          eval/s  clients  leases  optimiser\n";
  }
  Json list = Json::array();
  // Which campaign round each run is (campaigns run their rounds as runs).
  struct RoundOf { std::int64_t campaign; int round; };
  std::map<std::int64_t, RoundOf> round_of;
  std::string campaign_lines;
  auto campaigns = reader.value()->campaigns();
  if (!campaigns.ok()) return kErrors.fail_diagnostics(campaigns.errors());
  for (const store::CampaignInfo& c : campaigns.value()) {
    auto rounds = reader.value()->campaign_rounds(c.id);
    if (!rounds.ok()) return kErrors.fail_diagnostics(rounds.errors());
    for (const auto& r : rounds.value()) round_of[r.run] = {c.id, r.round};
    const std::optional<double> top = campaign::top_speed(rounds.value());
    campaign_lines += "campaign " + std::to_string(c.id) + " '" + c.name + "': " + std::string(store::to_string(c.state)) +
                      ", phase " + std::to_string(c.phase) + ", " + std::to_string(rounds.value().size()) +
                      " round(s), top speed " + service::fmt(top) + " m/s" + (c.outcome ? "; " + *c.outcome : "") + "\n";
  }
  std::string checks;
  for (const service::RunRow& r : runs.value()) {
    auto s = reader.value()->run_status(r.id);
    if (!s.ok()) return kErrors.fail_diagnostics(s.errors());
    const store::RunStatus& st = s.value();
    const store::RunLiveStats* rl = lv.run(r.id);
    const double rate = rl ? rl->evaluations_per_s : 0.0;
    const long long working = rl ? rl->clients_working : 0;
    const long long leases = rl ? rl->leases_outstanding : 0;
    const std::string state(store::to_string(st.state));
    // The run's best gait at half its step (species runs only).
    std::optional<GaitCheck> check;
    if (r.model_hash) {
      auto best = reader.value()->best_genome(r.id);
      if (best.ok() && best.value()) check = check_gait(*reader.value(), *r.model_hash, best.value()->genes);
    }
    if (check && !json) checks += "run " + std::to_string(r.id) + " best at half step " + describe_result(*check) + "\n";
    if (json) {
      Json j = Json::object();
      j["run"] = r.id;
      j["name"] = r.name;
      j["species"] = r.species;
      j["state"] = state;
      j["generation"] = st.generation;
      j["optimiser"] = r.optimiser_kind;
      j["max_generations"] = r.max_generations;
      j["population"] = st.population;
      j["generation_evaluated"] = st.generation_evaluated;
      j["evaluations"] = st.evaluations;
      j["best_fitness"] = json_number(st.best_fitness);
      j["mean_fitness"] = json_number(st.last_mean_fitness);
      j["generation_best_fitness"] = json_number(st.last_best_fitness);
      j["evaluations_per_s"] = json_number(rate);
      j["clients_connected"] = clients_connected;
      j["clients_working"] = working;
      j["leases_outstanding"] = leases;
      j["server_running"] = lv.server_running;
      add_json(j, check);
      if (const auto it = round_of.find(r.id); it != round_of.end()) {
        j["campaign"] = it->second.campaign;
        j["campaign_round"] = it->second.round;
      } else {
        j["campaign"] = nullptr;
        j["campaign_round"] = nullptr;
      }
      list.push_back(std::move(j));
    } else {
      char line[512];
      const std::string gen = std::to_string(st.generation) + "/" + std::to_string(r.max_generations);
      const std::string done = std::to_string(st.generation_evaluated) + "/" + std::to_string(st.population);
      std::snprintf(line, sizeof line, "%5lld  %-20s  %-10s  %11s  %11s  %12lld  %-12s  %-12s  %6.1f  %7lld  %6lld  %s\n",
                    static_cast<long long>(r.id), r.name.c_str(), state.c_str(), gen.c_str(), done.c_str(),
                    static_cast<long long>(st.evaluations), service::fmt(st.best_fitness).c_str(),
                    service::fmt(st.last_mean_fitness).c_str(), rate, working, leases, r.optimiser_kind.c_str());
      out += line;
    }
  }
  if (json) out = json_text(list) + "\n";
  else out += checks + campaign_lines;
  std::fputs(out.c_str(), stdout);
  return 0;
}

const bool kRegistered = register_command(
    {"status", "progress of every run in a server database (state, generation, rates, clients)", &run});

}  // namespace
}  // namespace strider::cli
