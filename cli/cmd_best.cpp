// strider best: the best genome of each species in a server database. A
// species' best is its best *verified* genome (re-evaluated bit-identically
// by a second client); a species with no verified genome yet shows its best
// unverified one, marked verified = false.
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
#include "common/core/reported_metrics.hpp"
#include "server/campaign/campaign_plan.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage =
    "usage: strider best --db FILE [--species NAME] [--json]\n"
    "  the best verified genome per species (model name, or objective name for synthetic runs),\n"
    "  with fitness and the gait metrics its client reported; species without a verified\n"
    "  genome show their best unverified one (verified: no)\n"
    "  --species NAME  only this species (case-insensitive; model name, objective name or hash)\n"
    "  --json          a list of objects: species, run, optimiser, fitness, speed_m_s, verified, genome, ...\n";

constexpr CommandErrors kErrors{"best"};
int fail(const std::string& message, int status = 2) { return kErrors.fail(message, status); }

struct Entry {
  std::string species;      // display name
  std::string species_key;  // hash or objective:NAME
  store::GenomeRecord best;
  bool verified = false;
  std::optional<GaitCheck> check;  // at half the run's step
};

int run(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db", "--species"}, {"--json", "--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db"}, kErrors)) return *stop;
  auto reader = service::open_reader(*a.value("--db"));
  if (!reader.ok()) return kErrors.fail_diagnostics(reader.errors());
  auto runs = service::list_runs(*reader.value());
  auto verified = runs.ok() ? reader.value()->best_verified_per_species()
                            : Result<std::vector<store::SpeciesBest>>(runs.errors());
  if (!verified.ok()) return kErrors.fail_diagnostics(verified.errors());

  // Species in order of their first run; which ones --species selects.
  const std::optional<std::string> wanted = a.value("--species");
  std::vector<std::string> order;
  std::map<std::string, std::string> names;
  std::map<std::string, std::vector<std::int64_t>> runs_of;
  std::map<std::int64_t, std::string> optimiser_of;  // run -> optimiser kind
  for (const service::RunRow& r : runs.value()) {
    optimiser_of[r.id] = r.optimiser_kind;
    if (!names.count(r.species_key)) order.push_back(r.species_key);
    names[r.species_key] = r.species;
    runs_of[r.species_key].push_back(r.id);
  }
  auto selected = [&](const std::string& key) {
    if (!wanted) return true;
    const std::string w = service::lower(*wanted);
    return service::lower(names[key]) == w || service::lower(key) == w || "objective:" + w == service::lower(key);
  };
  std::vector<std::string> keys;
  for (const auto& k : order)
    if (selected(k)) keys.push_back(k);
  if (wanted && keys.empty()) {
    std::string known;
    for (const auto& k : order) known += (known.empty() ? "" : ", ") + names[k];
    return fail("no species '" + *wanted + "' in " + *a.value("--db") +
                    (known.empty() ? " (it has no runs)" : " (species: " + known + ")"),
                1);
  }

  std::vector<Entry> entries;
  for (const auto& key : keys) {
    Entry e;
    e.species = names[key];
    e.species_key = key;
    bool found = false;
    for (const auto& v : verified.value())
      if (v.species == key) {
        e.best = v.best;
        e.verified = true;
        found = true;
      }
    if (!found) {
      // Best unverified over the species' runs; ties to the lower run.
      for (std::int64_t id : runs_of[key]) {
        auto g = reader.value()->best_genome(id);
        if (!g.ok()) return kErrors.fail_diagnostics(g.errors());
        if (g.value() && g.value()->status != "rejected" && (!found || g.value()->fitness > e.best.fitness)) {
          e.best = *g.value();
          found = true;
        }
      }
    }
    if (!found) continue;
    // Runs of one species under other settings (a search step, robust
    // starts) use variants of its model, each with its own hash: the
    // species' best is the best over all of them, verified first.
    auto same = std::find_if(entries.begin(), entries.end(), [&](const Entry& x) { return x.species == e.species; });
    if (same == entries.end()) entries.push_back(std::move(e));
    else if (std::make_pair(e.verified, e.best.fitness) > std::make_pair(same->verified, same->best.fitness))
      *same = std::move(e);
  }
  for (Entry& e : entries) e.check = check_gait(*reader.value(), e.species_key, e.best.genes);
  // A species' campaigns: the top speed of their good-quality rounds (the
  // method's answer), which need not be the best fitness above (a morphed
  // round starts faster, so its distance is not comparable).
  struct CampaignTop { std::int64_t campaign; std::string name; std::optional<double> speed; int round = -1; };
  std::map<std::string, std::vector<CampaignTop>> campaigns_of;  // species name -> campaigns
  auto campaigns = reader.value()->campaigns();
  if (!campaigns.ok()) return kErrors.fail_diagnostics(campaigns.errors());
  for (const auto& c : campaigns.value()) {
    const auto xml = reader.value()->model_xml(c.model_hash);
    if (!xml.ok() || !xml.value()) continue;
    const auto model = load_model_text(*xml.value(), "model " + c.model_hash);
    if (!model.ok()) continue;
    auto rounds = reader.value()->campaign_rounds(c.id);
    if (!rounds.ok()) continue;
    CampaignTop t{c.id, c.name, std::nullopt, -1};
    if (const auto top = campaign::top_round(rounds.value())) {
      t.speed = rounds.value()[*top].best_speed_m_s;
      t.round = rounds.value()[*top].round;
    }
    campaigns_of[model.value().name].push_back(t);
  }
  if (wanted && entries.empty()) return fail("species '" + *wanted + "' has no evaluated genome yet", 1);

  std::string out;
  if (a.has("--json")) {
    Json list = Json::array();
    for (const Entry& e : entries) {
      const store::EvaluationMetrics& m = e.best.metrics;
      Json j = Json::object();
      j["species"] = e.species;
      j["species_key"] = e.species_key;
      j["run"] = e.best.run;
      j["optimiser"] = optimiser_of[e.best.run];
      j["generation"] = e.best.generation;
      j["index"] = e.best.index;
      j["fitness"] = json_number(e.best.fitness);
      j["distance_m"] = json_number(m.distance_m);
      if (m.fell) j["fell"] = *m.fell; else j["fell"] = nullptr;
#define STRIDER_METRIC_JSON(name) j[#name] = json_number(m.name);
      STRIDER_REPORTED_METRICS(STRIDER_METRIC_JSON)
#undef STRIDER_METRIC_JSON
      add_json(j, e.check);
      Json cj = Json::array();
      for (const auto& t : campaigns_of[e.species]) {
        Json tj = Json::object();
        tj["campaign"] = t.campaign;
        tj["name"] = t.name;
        tj["top_speed_m_s"] = json_number(t.speed);
        if (t.round >= 0) tj["top_round"] = t.round; else tj["top_round"] = nullptr;
        cj.push_back(std::move(tj));
      }
      j["campaigns"] = std::move(cj);
      j["verified"] = e.verified;
      j["status"] = e.best.status;
      j["genome"] = e.best.genes;
      list.push_back(std::move(j));
    }
    out = json_text(list) + "\n";
  } else {
    if (entries.empty()) out = "no evaluated genome yet\n";
    for (const Entry& e : entries) {
      const store::EvaluationMetrics& m = e.best.metrics;
      out += e.species + ": fitness " + service::fmt(e.best.fitness) + " (run " + std::to_string(e.best.run) + ", " +
             optimiser_of[e.best.run] + ", generation " + std::to_string(e.best.generation) + ", individual " +
             std::to_string(e.best.index) + ", " + (e.verified ? "verified" : "NOT verified") + ")\n";
      out += "  speed " + service::fmt(m.speed_m_s, 4) + " m/s, cycle time " + service::fmt(m.cycle_time_s, 4) +
             " s, stride " + service::fmt(m.stride_length_m, 4) + " m, fell " +
             (m.fell ? (*m.fell ? "yes at " + service::fmt(m.fall_time_s, 4) + " s" : std::string("no")) : "-") +
             "\n";
      if (e.check) out += describe(*e.check);
      for (const auto& t : campaigns_of[e.species])
        out += "  campaign " + std::to_string(t.campaign) + " '" + t.name + "': top speed " + service::fmt(t.speed, 4) +
               " m/s" + (t.round >= 0 ? " (round " + std::to_string(t.round) + ")" : std::string(" (no good-quality round yet)")) +
               "\n";
    }
  }
  std::fputs(out.c_str(), stdout);
  return 0;
}

const bool kRegistered = register_command(
    {"best", "best (verified) genome per species in a server database, with gait metrics", &run});

}  // namespace
}  // namespace strider::cli
