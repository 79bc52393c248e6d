#pragma once
// One campaign record as `strider report` reads it: the record passes the
// import checks (cli/campaign_record.hpp), its top-speed round's gait
// metrics are the ones the record states (re-simulated by the exporting
// build), and its top gait is re-simulated here once, every step recorded,
// for the stick figures and the animation.
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cli/campaign_record.hpp"
#include "common/core/exact_number.hpp"
#include "common/genome/genome_file.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"
#include "server/campaign/campaign_plan.hpp"

namespace strider::cli {

// The top round's gait metrics. Each comes from the record's "resimulated"
// object where it holds the field, else from this build's re-simulation
// (from_record says which).
struct TopGait {
  int round = 0;
  double distance_m = 0, speed_m_s = 0, cycle_time_s = 0, stride_length_m = 0, leg_length_m = 0;
  double relative_stride = 0, froude = 0, duty_factor = 0, metabolic_energy_j = 0, mechanical_energy_j = 0;
  double dt_s = 0;  // step of the reported (worst) run
  std::map<std::string, bool> from_record;  // field name -> taken from the record
};

struct ReportRecord {
  std::string dir;
  std::string folder;   // "homo", "homo-vmax-12", "seed-spread/homo-seed-2"
  std::string species;  // "homo"
  std::string variant;  // "" for the species' own record, else "vmax-12"
  std::string state;    // as recorded: running, paused, done, cancelled
  std::optional<std::string> outcome;
  // Round 0's model: the one the campaign's tries ran on. Records with the
  // same hash are campaigns on the same model (other seeds, other rounds).
  std::string tries_model_hash;
  long long seed = 0;
  std::string morph_design;  // "ga 100 x 150": the morphing rounds' optimiser, population x generations
  long long evaluations = 0;
  double wall_s = 0;
  int rounds = 0, good_rounds = 0;  // rounds in the record (a running one included), good-quality ones
  // Morphing rounds before the first good-quality one (docs/campaigns.md
  // "Bridging"; not the method's): 0 when a try was good quality.
  int bridging_rounds = 0;
  std::map<std::string, int> provenance;  // the top (else round 0) model's SOURCED/DERIVED/PLACEHOLDER counts
  std::vector<ProvenanceItem> placeholders;  // that model's PLACEHOLDER items
  double mass_kg = 0, leg_length_m = 0;
  // The bar its rounds were judged by (the model's good_quality_distance_m;
  // every round of a campaign keeps round 0's).
  double good_quality_distance_m = kMethodGoodQualityDistanceM;
  double time_limit_s = 0;
  double bar_froude = 0;  // (bar / time limit)^2 / (g h): the bar's mean speed as a Froude number
  std::optional<TopGait> top;  // nothing: no good-quality round yet
  std::optional<CompiledModel> top_model;
  std::vector<double> top_genes;
  sim::EvaluationResult top_run;  // the re-simulation, kinematics every step
};

// The species a record folder belongs to: the folder's own name when that is
// a species, else the longest species S with the folder named S-VARIANT.
// Nothing for a folder that names no species.
inline std::optional<std::pair<std::string, std::string>> split_record_folder(
    const std::string& folder, const std::vector<std::string>& species) {
  std::optional<std::pair<std::string, std::string>> best;
  for (const auto& s : species) {
    if (folder == s) return std::make_pair(s, std::string());
    if (folder.size() > s.size() + 1 && folder.compare(0, s.size() + 1, s + "-") == 0 &&
        (!best || s.size() > best->first.size()))
      best = std::make_pair(s, folder.substr(s.size() + 1));
  }
  return best;
}

// "ga 100 x 150": the morphing rounds' optimiser, population x generations
// (campaign::round_optimiser: the campaign's own when it has no morphing
// one). The record's parameters passed the import checks.
inline std::string morph_design_text(const store::CampaignInfo& c) {
  const store::CampaignInfo::OptimiserSpec m = campaign::round_optimiser(c, 2);
  const auto design = [](const auto& params) {
    return params.ok() ? std::to_string(params.value().population_size) + " x " +
                             std::to_string(params.value().max_generations)
                       : std::string("?");
  };
  return m.kind + " " +
         (m.kind == "ga" ? design(opt::GaParams::from_text(m.params)) : design(opt::CmaesParams::from_text(m.params)));
}

inline Result<ReportRecord> read_report_record(const std::string& dir, const std::string& folder,
                                               const std::vector<std::string>& species) {
  auto fail = [&](const std::string& message) {
    return Result<ReportRecord>::failure(Diagnostic{dir, 0, "", "", message});
  };
  const auto names = split_record_folder(folder, species);
  if (!names) return fail("the folder name is neither a bundled species nor SPECIES-VARIANT");
  auto checked = read_campaign_record(dir);
  if (!checked.ok()) return Result<ReportRecord>(checked.errors());
  const nlohmann::json& j = checked.value().document;
  ReportRecord r;
  r.dir = dir;
  r.folder = folder;
  r.species = names->first;
  r.variant = names->second;
  r.state = j.value("state", std::string());
  if (j.contains("outcome") && j["outcome"].is_string()) r.outcome = j["outcome"].get<std::string>();
  r.seed = static_cast<long long>(checked.value().info.seed);
  r.morph_design = morph_design_text(checked.value().info);
  if (j.contains("evaluations") && j["evaluations"].is_number_integer()) r.evaluations = j["evaluations"].get<long long>();
  if (j.contains("wall_s") && j["wall_s"].is_number()) r.wall_s = j["wall_s"].get<double>();
  // Every round in the record, the one still running included (its
  // evaluations are in the total), as results/README.md counts them.
  std::vector<store::CampaignRound> phases;  // each round's phase and quality, for campaign::bridging
  for (const auto& round : j["rounds"]) {
    if (r.rounds == 0) r.tries_model_hash = round.value("model_hash", std::string());
    ++r.rounds;
    store::CampaignRound& p = phases.emplace_back();
    p.phase = round.value("phase", 0);
    if (round.contains("good_quality") && round["good_quality"].is_boolean())
      p.good_quality = round["good_quality"].get<bool>();
    if (p.good_quality.value_or(false)) ++r.good_rounds;
  }
  for (std::size_t i = 0; i < phases.size(); ++i)
    if (campaign::bridging(phases, i)) ++r.bridging_rounds;

  // The top model (or round 0's, while there is none) gives mass and h.
  const bool has_top = j.contains("top_round") && j["top_round"].is_number_integer();
  const int top_round = has_top ? j["top_round"].get<int>() : 0;
  const std::string stem = dir + "/" + (has_top ? std::string("top") : std::string("rounds/round-00"));
  auto model = load_model_file(stem + ".xml");
  if (!model.ok()) return Result<ReportRecord>(model.errors());
  r.mass_kg = model.value().total_mass_kg;
  r.leg_length_m = model.value().leg_length_m;
  r.good_quality_distance_m = model.value().evaluation.good_quality_distance_m;
  r.time_limit_s = model.value().world.time_limit_s;
  r.bar_froude = std::pow(r.good_quality_distance_m / r.time_limit_s, 2) /
                 (model.value().world.gravity_m_s2 * model.value().leg_length_m);
  for (const auto& p : model.value().provenance)
    if (p.status == "PLACEHOLDER") r.placeholders.push_back(p);
  if (j.contains("top_model_provenance") && j["top_model_provenance"].is_object()) {
    for (const auto& [status, n] : j["top_model_provenance"].items())
      if (n.is_number_integer()) r.provenance[status] = n.get<int>();
  } else {
    for (const auto& p : model.value().provenance) ++r.provenance[p.status];
  }
  if (!has_top) return r;

  auto genes = genome::load_genome_file(stem + ".genome");
  if (!genes.ok()) return Result<ReportRecord>(genes.errors());
  const nlohmann::json* recorded = nullptr;
  for (const auto& round : j["rounds"])
    if (round.value("round", -1) == top_round && round.contains("resimulated")) recorded = &round["resimulated"];
  // Every step of the reported run: Figure 1 picks frames within one cycle,
  // the animation every 40 ms. Asking for the finest step's interval makes
  // a coarser run of a robust evaluation record every step as well.
  sim::EvaluationOptions o;
  o.kinematics_interval_s = model.value().evaluation.finest_dt_s(model.value().world.dt_s);
  auto run = sim::evaluate(model.value(), genes.value(), o, stem + ".genome");
  if (!run.ok()) return Result<ReportRecord>(run.errors());
  const sim::EvaluationResult& e = run.value();
  if (e.fell || e.diverged) return fail("the top gait falls when re-simulated on this build: " + e.fall_reason);

  TopGait g;
  g.round = top_round;
  std::string mismatch;
  const auto take = [&](const char* field, double simulated, double* out) {
    const bool in_record = recorded && recorded->contains(field) && (*recorded)[field].is_number();
    *out = in_record ? (*recorded)[field].get<double>() : simulated;
    g.from_record[field] = in_record;
    if (in_record && *out != simulated && mismatch.empty())
      mismatch = std::string(field) + ": recorded " + exact_number(*out) + ", this build " +
                 exact_number(simulated);
  };
  take("distance_m", e.distance_m, &g.distance_m);
  take("speed_m_s", e.speed_m_s, &g.speed_m_s);
  take("cycle_time_s", e.cycle_time_s, &g.cycle_time_s);
  take("stride_length_m", e.stride_length_m, &g.stride_length_m);
  take("leg_length_m", e.leg_length_m, &g.leg_length_m);
  take("relative_stride", e.relative_stride, &g.relative_stride);
  take("froude", e.froude, &g.froude);
  take("duty_factor", e.duty_factor, &g.duty_factor);
  take("metabolic_energy_j", e.metabolic_energy_j, &g.metabolic_energy_j);
  take("mechanical_energy_j", e.mechanical_energy_j, &g.mechanical_energy_j);
  take("dt_s", e.dt_s, &g.dt_s);
  // The figures draw this run: it must be the gait the table quotes.
  if (!mismatch.empty()) return fail("the top gait's re-simulation differs from the record (" + mismatch + ")");
  r.top = std::move(g);
  r.top_genes = genes.value();
  r.top_model = std::move(model).value();
  r.top_run = std::move(run).value();
  return r;
}

}  // namespace strider::cli
