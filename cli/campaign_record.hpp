#pragma once
// Reading a campaign record (strider campaign export's DIR) back: every
// value checked before anything is written, each error naming the file
// and field. The rounds' models must hash to their recorded hashes, the
// best genomes must match their genome files and re-simulate on this build
// to the recorded fitness, bit for bit.
#include <bit>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/campaign_settings_json.hpp"
#include "common/core/exact_number.hpp"
#include "common/core/result.hpp"
#include "common/core/sha256.hpp"
#include "common/genome/genome_file.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/gait_quality.hpp"
#include "server/campaign/campaign_plan.hpp"
#include "server/opt/cmaes_params.hpp"
#include "server/opt/ga_params.hpp"
#include "server/store/store_types.hpp"

namespace strider::cli {

struct CampaignRecord {
  store::CampaignInfo info;
  std::vector<store::CampaignRound> rounds;                  // the completed ones, in order
  std::vector<std::pair<std::string, std::string>> models;   // hash, text
  // The whole campaign.json as read, for readers that need more than an
  // import does (strider report: each round's recorded metrics, totals).
  nlohmann::json document;
};

inline Result<CampaignRecord> read_campaign_record(const std::string& dir) {
  const std::string file = dir + "/campaign.json";
  auto error = [&](const std::string& where, const std::string& field, const std::string& message) {
    return Result<CampaignRecord>::failure(Diagnostic{where, 0, "", field, message});
  };
  auto read = [](const std::string& path, std::string* out) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::stringstream s;
    s << in.rdbuf();
    *out = s.str();
    return true;
  };
  std::string text;
  if (!read(file, &text)) return error(file, "", "cannot read the record");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return error(file, "", std::string("not JSON: ") + e.what());
  }
  CampaignRecord rec;
  store::CampaignInfo& c = rec.info;
  // Field readers: a missing field or one of the wrong type is named.
  std::string bad;
  auto str = [&](const nlohmann::json& o, const char* k, std::string* v) {
    if (!bad.empty()) return;
    if (!o.contains(k) || !o[k].is_string()) bad = k;
    else *v = o[k].get<std::string>();
  };
  auto num = [&](const nlohmann::json& o, const char* k, double* v) {
    if (!bad.empty()) return;
    if (!o.contains(k) || !o[k].is_number()) bad = k;
    else *v = o[k].get<double>();
  };
  auto integer = [&](const nlohmann::json& o, const char* k, long long lo, long long hi, long long* v) {
    if (!bad.empty()) return;
    if (!o.contains(k) || !o[k].is_number_integer() || o[k].get<long long>() < lo || o[k].get<long long>() > hi) bad = k;
    else *v = o[k].get<long long>();
  };
  if (const auto problem = read_campaign_settings(j, c)) return error(file, problem->first, problem->second);
  if (!(j.contains("rounds") && j["rounds"].is_array())) return error(file, "rounds", "missing or not a valid value");
  const auto kind_errors = [](const std::string& kind) {
    return kind == "ga" || kind == "cmaes" ? std::optional<std::string>()
                                           : std::optional<std::string>("'" + kind + "' is not ga or cmaes");
  };
  if (const auto e = kind_errors(c.optimiser_kind)) return error(file, "optimiser", *e);
  if (c.morph_optimiser) {
    if (const auto e = kind_errors(c.morph_optimiser->kind)) return error(file, "morph_optimiser", *e);
  }
  const auto params_errors_of = [](const std::string& kind, const std::string& text, const char* key) {
    return kind == "ga" ? opt::GaParams::from_text(text, key).errors() : opt::CmaesParams::from_text(text, key).errors();
  };
  const auto params_errors = [&](const std::string& text, const char* key) {
    return params_errors_of(c.optimiser_kind, text, key);
  };
  if (const Diagnostics d = params_errors(c.optimiser_params, "optimiser_params"); !d.empty())
    return error(file, "optimiser_params", d.front().message);
  if (c.try_optimiser_params) {
    if (const Diagnostics d = params_errors(*c.try_optimiser_params, "try_optimiser_params"); !d.empty())
      return error(file, "try_optimiser_params", d.front().message);
  }
  if (c.morph_optimiser) {
    if (const Diagnostics d = params_errors_of(c.morph_optimiser->kind, c.morph_optimiser->params, "morph_optimiser_params");
        !d.empty())
      return error(file, "morph_optimiser_params", d.front().message);
  }

  int expected_round = 0;
  for (const nlohmann::json& r : j["rounds"]) {
    const std::string where = file + " round " + std::to_string(expected_round);
    if (!r.is_object()) return error(where, "", "not an object");
    if (r.contains("good_quality") && r["good_quality"].is_null()) break;  // the round that was running: not imported
    store::CampaignRound round;
    long long index = 0, rphase = 0;
    bool gq = false;
    integer(r, "round", expected_round, expected_round, &index);
    integer(r, "phase", 1, 2, &rphase);
    str(r, "model_hash", &round.model_hash);
    if (bad.empty() && !(r.contains("good_quality") && r["good_quality"].is_boolean())) bad = "good_quality";
    if (!bad.empty()) return error(where, bad, "missing or not a valid value");
    gq = r["good_quality"].get<bool>();
    round.round = static_cast<int>(index);
    round.phase = static_cast<int>(rphase);
    round.good_quality = gq;
    if (r.contains("best_speed_m_s") && r["best_speed_m_s"].is_number()) round.best_speed_m_s = r["best_speed_m_s"].get<double>();
    if (r.contains("evaluations") && r["evaluations"].is_number_integer()) round.evaluations = r["evaluations"].get<long long>();
    if (r.contains("wall_s") && r["wall_s"].is_number()) round.wall_s = r["wall_s"].get<double>();

    const std::string stem = dir + "/rounds/round-" + (round.round < 10 ? "0" : "") + std::to_string(round.round);
    std::string xml;
    if (!read(stem + ".xml", &xml)) return error(stem + ".xml", "", "cannot read the round's model");
    if (sha256_hex(xml) != round.model_hash)
      return error(stem + ".xml", "", "does not hash to the round's model_hash " + round.model_hash + ": the file was changed");
    const auto model = load_model_text(xml, stem + ".xml");
    if (!model.ok()) return Result<CampaignRecord>(model.errors());
    if (r.contains("best_genome")) {
      if (!r["best_genome"].is_array()) return error(where, "best_genome", "not an array of numbers");
      for (const auto& g : r["best_genome"]) {
        if (!g.is_number()) return error(where, "best_genome", "not an array of numbers");
        round.best_genes.push_back(g.get<double>());
      }
      double fitness = 0;
      num(r, "best_fitness", &fitness);
      if (!bad.empty()) return error(where, bad, "missing or not a number");
      round.best_fitness = fitness;
      const auto file_genes = genome::load_genome_file(stem + ".genome");
      if (!file_genes.ok()) return Result<CampaignRecord>(file_genes.errors());
      if (file_genes.value().size() != round.best_genes.size() ||
          !std::equal(file_genes.value().begin(), file_genes.value().end(), round.best_genes.begin(),
                      [](double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); }))
        return error(stem + ".genome", "", "differs from the record's best_genome");
      const auto e = sim::evaluate(model.value(), round.best_genes, {}, stem + ".genome");
      if (!e.ok()) return Result<CampaignRecord>(e.errors());
      if (std::bit_cast<std::uint64_t>(e.value().fitness) != std::bit_cast<std::uint64_t>(fitness))
        return error(where, "best_fitness",
                     "does not reproduce on this build: recorded " + exact_number(fitness) + ", simulated " +
                         exact_number(e.value().fitness));
      round.best_fell = e.value().fell;
      round.best_distance_m = e.value().distance_m;
      // The campaign's rule (server/campaign/campaign_plan.hpp): no fall, at
      // least the model's bar, and still up at half the campaign's step.
      bool rule = sim::good_quality(model.value(), e.value());
      if (rule) {
        const auto up = campaign::stays_up_at_half_step(model.value(), round.best_genes);
        if (!up.ok()) return Result<CampaignRecord>(up.errors());
        rule = up.value();
      }
      if (gq != rule) return error(where, "good_quality", "contradicts the re-simulated best");
    } else if (gq) {
      return error(where, "best_genome", "a good-quality round needs its best");
    }
    rec.models.emplace_back(round.model_hash, xml);
    rec.rounds.push_back(std::move(round));
    ++expected_round;
  }
  if (rec.rounds.empty()) return error(file, "rounds", "no completed round to continue from");
  if (rec.rounds.front().model_hash != c.model_hash)
    return error(file, "model_hash", "is not round 0's model");
  rec.document = std::move(j);
  return rec;
}

}  // namespace strider::cli
