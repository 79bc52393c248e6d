#include "server/http/dashboard_api.hpp"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "server/campaign/campaign_plan.hpp"
#include "server/http/dashboard_queries.hpp"

namespace strider::server::http {
namespace {

using nlohmann::json;

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(); }

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// "12" -> 12; anything but a plain positive decimal -> nothing.
std::optional<std::int64_t> parse_id(std::string_view text) {
  if (text.empty() || text.size() > 18) return std::nullopt;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < 0) return std::nullopt;
  return v;
}

std::vector<std::string_view> split_path(std::string_view path) {
  std::vector<std::string_view> parts;
  while (!path.empty()) {
    if (path.front() == '/') {
      path.remove_prefix(1);
      continue;
    }
    const auto slash = path.find('/');
    parts.push_back(path.substr(0, slash));
    if (slash == std::string_view::npos) break;
    path.remove_prefix(slash);
  }
  return parts;
}

HttpResponse store_error(const Diagnostics& errors) {
  const std::string text = to_string(errors);
  // StoreReader reports a missing row as "... not found".
  return json_error(text.find("not found") != std::string::npos ? 404 : 500, text);
}

}  // namespace

Result<std::unique_ptr<DashboardApi>> DashboardApi::open(const std::string& db_path, std::shared_ptr<LiveBoard> live) {
  auto reader = store::StoreReader::open(db_path);
  if (!reader.ok()) return reader.errors();
  return std::unique_ptr<DashboardApi>(new DashboardApi(std::move(reader).value(), std::move(live)));
}

HttpResponse DashboardApi::get(std::string_view path) {
  const auto p = split_path(path);
  const auto id = [&](std::size_t i) { return i < p.size() ? parse_id(p[i]) : std::nullopt; };
  if (p.size() == 1 && p[0] == "overview") return overview();
  if (p.size() == 1 && p[0] == "runs") {
    auto runs = runs_json();
    return runs.ok() ? json_ok(runs.value()) : store_error(runs.errors());
  }
  if (p.size() == 1 && p[0] == "campaigns") {
    auto campaigns = campaigns_json(std::nullopt);
    return campaigns.ok() ? json_ok(campaigns.value()) : store_error(campaigns.errors());
  }
  if (p.size() == 1 && p[0] == "clients") return json_ok(clients_json());
  if (p.size() == 3 && p[0] == "runs" && id(1) && p[2] == "generations") return generations(*id(1));
  if (p.size() == 3 && p[0] == "runs" && id(1) && p[2] == "gait") return run_gait(*id(1));
  if (p.size() == 2 && p[0] == "campaigns" && id(1)) {
    auto c = campaigns_json(*id(1));
    if (!c.ok()) return store_error(c.errors());
    if (c.value().empty()) return json_error(404, "no campaign " + std::string(p[1]));
    return json_ok(c.value()[0]);
  }
  if (p.size() == 5 && p[0] == "campaigns" && id(1) && p[2] == "rounds" && id(3) && p[4] == "gait")
    return round_gait(*id(1), *id(3));
  return json_error(404, "no such API path: /api" + std::string(path));
}

Result<json> DashboardApi::runs_json() {
  auto runs = reader_->run_rows();
  if (!runs.ok()) return runs.errors();
  auto campaigns = reader_->campaigns();
  if (!campaigns.ok()) return campaigns.errors();
  std::map<std::int64_t, std::pair<std::int64_t, int>> round_of;  // run -> (campaign, round)
  for (const auto& c : campaigns.value()) {
    auto rounds = reader_->campaign_rounds(c.id);
    if (!rounds.ok()) return rounds.errors();
    for (const auto& r : rounds.value())
      if (r.run != 0) round_of[r.run] = {c.id, r.round};
  }
  const auto live = live_ ? live_->latest() : nullptr;
  json out = json::array();
  for (const store::RunRow& r : runs.value()) {
    json j{{"id", r.id},
           {"name", r.name},
           {"species", r.species},
           {"state", std::string(store::to_string(r.state))},
           {"optimiser", r.optimiser_kind},
           {"generation", r.generation},
           {"max_generations", r.max_generations},
           {"evaluations", r.evaluations},
           {"best_fitness", optional_json(r.best_fitness)},
           {"has_body", r.model_hash.has_value()},
           {"parent_run", r.parent_run ? json(*r.parent_run) : json()},
           {"created_ms", r.created_ms},
           {"updated_ms", r.updated_ms}};
    // The current generation's progress: only for runs still going (a
    // count over one generation's rows each).
    json population, evaluated, mean;
    if (r.state == store::RunState::running || r.state == store::RunState::pending ||
        r.state == store::RunState::paused) {
      auto s = reader_->run_status(r.id);
      if (!s.ok()) return s.errors();
      population = s.value().population;
      evaluated = s.value().generation_evaluated;
    }
    j["population"] = population;
    j["generation_evaluated"] = evaluated;
    double rate = 0;
    std::int64_t working = 0, leases = 0;
    if (live)
      for (const auto& l : live->runs)
        if (l.run == r.id) {
          rate = l.evaluations_per_s;
          working = l.clients_working;
          leases = l.leases_outstanding;
        }
    j["evaluations_per_s"] = rate;
    j["clients_working"] = working;
    j["leases_outstanding"] = leases;
    if (const auto it = round_of.find(r.id); it != round_of.end()) {
      j["campaign"] = it->second.first;
      j["campaign_round"] = it->second.second;
    } else {
      j["campaign"] = nullptr;
      j["campaign_round"] = nullptr;
    }
    out.push_back(std::move(j));
  }
  return out;
}

Result<json> DashboardApi::campaigns_json(std::optional<std::int64_t> only) {
  std::vector<store::CampaignInfo> list;
  if (only) {
    auto c = reader_->campaign(*only);
    if (!c.ok()) return json::array();  // the caller says 404
    list.push_back(c.value());
  } else {
    auto all = reader_->campaigns();
    if (!all.ok()) return all.errors();
    list = all.value();
  }
  json out = json::array();
  for (const auto& c : list) {
    auto rounds = reader_->campaign_rounds(c.id);
    if (!rounds.ok()) return rounds.errors();
    json rs = json::array();
    for (std::size_t i = 0; i < rounds.value().size(); ++i) {
      const store::CampaignRound& r = rounds.value()[i];
      rs.push_back({{"round", r.round},
                    {"phase", r.phase},
                    {"bridging", campaign::bridging(rounds.value(), i)},
                    {"run", r.run == 0 ? json() : json(r.run)},
                    {"best_fitness", optional_json(r.best_fitness)},
                    {"best_speed_m_s", optional_json(r.best_speed_m_s)},
                    {"best_distance_m", optional_json(r.best_distance_m)},
                    {"best_fell", r.best_fell ? json(*r.best_fell) : json()},
                    {"good_quality", r.good_quality ? json(*r.good_quality) : json()},
                    {"evaluations", r.evaluations ? json(*r.evaluations) : json()},
                    {"wall_s", optional_json(r.wall_s)}});
    }
    out.push_back({{"id", c.id},
                   {"name", c.name},
                   {"state", std::string(store::to_string(c.state))},
                   {"phase", c.phase},
                   {"optimiser", c.optimiser_kind},
                   {"min_rounds", c.min_rounds},
                   {"max_rounds", c.max_rounds},
                   {"bridge_rounds", c.bridge_rounds},
                   {"top_speed_m_s", optional_json(campaign::top_speed(rounds.value()))},
                   {"outcome", c.outcome ? json(*c.outcome) : json()},
                   {"rounds", std::move(rs)}});
  }
  return out;
}

json DashboardApi::clients_json() {
  const auto live = live_ ? live_->latest() : nullptr;
  json clients = json::array();
  double total = 0;
  if (live)
    for (const auto& c : live->clients) {
      total += c.evaluations_per_s;
      clients.push_back({{"id", c.id},
                         {"name", c.name},
                         {"peer", c.peer},
                         {"connections", c.connections},
                         {"results", c.results},
                         {"evaluations_per_s", c.evaluations_per_s}});
    }
  return {{"updated_ms", live ? json(live->updated_ms) : json()},
          {"clients_connected", clients.size()},
          {"evaluations_per_s", total},
          {"clients", std::move(clients)}};
}

HttpResponse DashboardApi::overview() {
  auto runs = runs_json();
  if (!runs.ok()) return store_error(runs.errors());
  auto campaigns = campaigns_json(std::nullopt);
  if (!campaigns.ok()) return store_error(campaigns.errors());
  const auto live = live_ ? live_->latest() : nullptr;
  json server{{"pid", static_cast<std::int64_t>(::getpid())},
              {"listen", live ? json(live->listen) : json()},
              {"started_ms", live ? json(live->started_ms) : json()}};
  return json_ok({{"now_ms", now_ms()},
                  {"server", std::move(server)},
                  {"runs", std::move(runs).value()},
                  {"campaigns", std::move(campaigns).value()},
                  {"clients", clients_json()}});
}

HttpResponse DashboardApi::generations(std::int64_t run) {
  auto info = reader_->run_info(run);
  if (!info.ok()) return store_error(info.errors());
  auto points = generation_history(*reader_, run, kMaxCurvePoints);
  if (!points.ok()) return store_error(points.errors());
  json out = json::array();
  for (const auto& g : points.value())
    out.push_back({{"generation", g.generation},
                   {"best_fitness", optional_json(g.best_fitness)},
                   {"mean_fitness", optional_json(g.mean_fitness)},
                   {"completed_ms", g.completed_ms}});
  return json_ok({{"run", run}, {"generations", std::move(out)}});
}

HttpResponse DashboardApi::gait_response(const std::string& model_hash, const store::GenomeRecord& best,
                                         json source) {
  auto xml = reader_->model_xml(model_hash);
  if (!xml.ok()) return store_error(xml.errors());
  if (!xml.value()) return json_error(404, "model " + model_hash + " is not stored");
  const GaitCache::Entry e = gaits_.request(model_hash, *xml.value(), best.genes);
  source["generation"] = best.generation;
  source["index"] = best.index;
  source["fitness"] = best.fitness;
  source["status"] = best.status;
  if (e.state == GaitCache::State::computing) {
    HttpResponse r = json_ok({{"state", "computing"}, {"retry_after_ms", 500}, {"source", std::move(source)}});
    r.status = 202;
    return r;
  }
  if (e.state == GaitCache::State::failed) return json_error(422, "the best genome cannot be simulated: " + e.error);
  return json_ok({{"state", "ready"}, {"source", std::move(source)}, {"gait", *e.gait}});
}

HttpResponse DashboardApi::run_gait(std::int64_t run) {
  auto info = reader_->run_info(run);
  if (!info.ok()) return store_error(info.errors());
  if (!info.value().model_hash)
    return json_error(404, "run " + std::to_string(run) + " optimises the objective '" +
                               info.value().objective.value_or("") + "': it has no body to draw");
  auto best = reader_->best_genome(run);
  if (!best.ok()) return store_error(best.errors());
  if (!best.value()) return json_error(404, "run " + std::to_string(run) + " has no result yet");
  return gait_response(*info.value().model_hash, *best.value(), {{"kind", "run"}, {"run", run}});
}

HttpResponse DashboardApi::round_gait(std::int64_t campaign_id, std::int64_t round) {
  auto rounds = reader_->campaign_rounds(campaign_id);
  if (!rounds.ok()) return store_error(rounds.errors());
  for (const auto& r : rounds.value()) {
    if (r.round != round) continue;
    auto best = campaign::round_best(r, [this](std::int64_t run) { return reader_->best_genome(run); });
    if (!best.ok()) return store_error(best.errors());
    if (!best.value())
      return json_error(404, "round " + std::to_string(round) + " of campaign " + std::to_string(campaign_id) +
                                 " has no result yet");
    return gait_response(r.model_hash, *best.value(),
                         {{"kind", "campaign_round"}, {"campaign", campaign_id}, {"round", round},
                          {"run", r.run == 0 ? json() : json(r.run)}});
  }
  return json_error(404, "no round " + std::to_string(round) + " in campaign " + std::to_string(campaign_id));
}

}  // namespace strider::server::http
