#pragma once
// Table 1 of the report: one row per bundled species, from its campaign
// record (results/SPECIES/), or "no record yet". table1.csv holds the
// records' numbers exactly; table1.md rounds them for reading and says in
// its notes which values are provisional or rest on placeholders.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cli/report_csv.hpp"
#include "cli/report_energy.hpp"
#include "cli/report_probes.hpp"
#include "cli/report_record.hpp"

namespace strider::cli {

struct SpeciesRow {
  std::string species;
  double mass_kg = 0, leg_length_m = 0;  // the record's model, else the bundled model
  const ReportRecord* record = nullptr;  // nothing: no record yet
  std::vector<ProbeOutcome> probes;
  std::optional<EnergyRun> energy;  // the top gait at an eighth of its finest search step
  // Every record whose tries ran on the record's model (record among them),
  // fastest top gait first, those without one last.
  std::vector<const ReportRecord*> same_model;
  // The species' campaigns at another bar than the method's (not in the
  // row: an answer to another question), fastest first.
  std::vector<const ReportRecord*> other_bar;
};

// Fastest top gait first, records without one last (stable).
inline void sort_fastest_first(std::vector<const ReportRecord*>& records) {
  std::stable_sort(records.begin(), records.end(), [](const ReportRecord* x, const ReportRecord* y) {
    const double vx = x->top ? x->top->speed_m_s : -1, vy = y->top ? y->top->speed_m_s : -1;
    return vx > vy;
  });
}

// The campaigns of `all` on `own`'s model, ordered as SpeciesRow::same_model.
inline std::vector<const ReportRecord*> campaigns_on_model(const ReportRecord& own,
                                                           const std::vector<const ReportRecord*>& all) {
  std::vector<const ReportRecord*> same;
  for (const ReportRecord* r : all)
    if (r->tries_model_hash == own.tries_model_hash) same.push_back(r);
  sort_fastest_first(same);
  return same;
}

// The campaigns of `all` on `species` judged by another bar than the
// method's 15 m, ordered as SpeciesRow::other_bar.
inline std::vector<const ReportRecord*> campaigns_at_other_bar(const std::string& species,
                                                               const std::vector<const ReportRecord*>& all) {
  std::vector<const ReportRecord*> other;
  for (const ReportRecord* r : all)
    if (r->species == species && r->good_quality_distance_m != kMethodGoodQualityDistanceM) other.push_back(r);
  sort_fastest_first(other);
  return other;
}

// l/h = coefficient x (u^2/gh)^exponent, least squares in log-log.
struct PowerLaw {
  double coefficient = 0, exponent = 0;
  std::size_t points = 0;
};

inline std::optional<PowerLaw> fit_power_law(const std::vector<std::pair<double, double>>& froude_lh) {
  const double n = static_cast<double>(froude_lh.size());
  if (froude_lh.size() < 2) return std::nullopt;
  double mx = 0, my = 0;
  for (const auto& [f, l] : froude_lh) {
    mx += std::log10(f) / n;
    my += std::log10(l) / n;
  }
  double sxy = 0, sxx = 0;
  for (const auto& [f, l] : froude_lh) {
    sxy += (std::log10(f) - mx) * (std::log10(l) - my);
    sxx += (std::log10(f) - mx) * (std::log10(f) - mx);
  }
  if (!(sxx > 0)) return std::nullopt;
  PowerLaw p;
  p.exponent = sxy / sxx;
  p.coefficient = std::pow(10.0, my - p.exponent * mx);
  p.points = froude_lh.size();
  return p;
}


// Why a record's values are not final, or empty.
inline std::string provisional_reason(const ReportRecord& r) {
  if (r.state == "done") return "";
  return "campaign " + r.state + ", not at its plateau: the top speed may still rise";
}

// "no good-quality gait in 3 tries" (a record without a top round; "and 2
// bridging rounds" when it bridged).
inline std::string no_gait_text(const ReportRecord& r) {
  const int tries = r.rounds - r.bridging_rounds;
  return std::string("no good-quality gait ") + (r.state == "done" || r.state == "cancelled" ? "" : "yet ") + "in " +
         std::to_string(tries) + (tries == 1 ? " try" : " tries") +
         (r.bridging_rounds == 0 ? ""
                                 : " and " + std::to_string(r.bridging_rounds) +
                                       (r.bridging_rounds == 1 ? " bridging round" : " bridging rounds"));
}

inline std::string state_text(const ReportRecord& r) { return r.state + (r.outcome ? ": " + *r.outcome : ""); }

inline std::string table1_csv(const std::vector<SpeciesRow>& rows) {
  std::string out = csv_row({"species", "record", "mass_kg", "leg_length_m", "top_speed_m_s", "cycle_time_s",
                             "stride_length_m", "relative_stride", "froude", "duty_factor", "distance_m",
                             "metabolic_energy_j", "mechanical_energy_j", "energy_dt_s", "energy_distance_m",
                             "energy_fall_time_s", "metabolic_energy_per_m_j_m", "net_muscle_work_per_m_j_m",
                             "cost_of_transport_j_kg_m", "top_round", "rounds",
                             "good_quality_rounds", "evaluations", "probes_passed", "probes_run", "sourced", "derived",
                             "placeholder", "campaigns_on_model", "fastest_on_model_m_s", "fastest_on_model_record",
                             "bridging_rounds", "state", "provisional"});
  for (const SpeciesRow& s : rows) {
    std::vector<std::string> f{s.species, s.record ? s.record->folder : "", csv_number(s.mass_kg),
                               csv_number(s.leg_length_m)};
    const TopGait* g = s.record && s.record->top ? &*s.record->top : nullptr;
    if (g && s.energy) {
      const EnergyRun& e = *s.energy;
      for (const double v : {g->speed_m_s, g->cycle_time_s, g->stride_length_m, g->relative_stride, g->froude,
                             g->duty_factor, g->distance_m, g->metabolic_energy_j, g->mechanical_energy_j, e.dt_s,
                             e.distance_m, e.fall_time_s, e.metabolic_per_m(), e.net_work_per_m(),
                             e.metabolic_per_m() / s.mass_kg})
        f.push_back(csv_number(v));
      f.push_back(std::to_string(g->round));
    } else {
      f.insert(f.end(), 16, "");
    }
    if (s.record) {
      const ReportRecord& r = *s.record;
      f.push_back(std::to_string(r.rounds));
      f.push_back(std::to_string(r.good_rounds));
      f.push_back(std::to_string(r.evaluations));
      f.push_back(g ? std::to_string(probes_passed(s.probes)) : "");
      f.push_back(g ? std::to_string(probes_ran(s.probes)) : "");
      for (const char* p : {"SOURCED", "DERIVED", "PLACEHOLDER"})
        f.push_back(r.provenance.count(p) ? std::to_string(r.provenance.at(p)) : "");
      f.push_back(std::to_string(s.same_model.size()));
      const ReportRecord* fastest = s.same_model.empty() || !s.same_model[0]->top ? nullptr : s.same_model[0];
      f.push_back(fastest ? csv_number(fastest->top->speed_m_s) : "");
      f.push_back(fastest ? csv_text(fastest->folder) : "");
      f.push_back(std::to_string(r.bridging_rounds));
      f.push_back(csv_text(g ? state_text(r) : state_text(r) + "; " + no_gait_text(r)));
      f.push_back(csv_text(provisional_reason(r)));
    } else {
      f.insert(f.end(), 12, "");
      f.push_back("no record yet");
      f.push_back("");
    }
    out += csv_row(f);
  }
  return out;
}

inline std::string md_number(double v, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// 169622 -> "169,622".
inline std::string md_count(long long n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

// "homo" -> "*Homo*".
inline std::string md_genus(const std::string& species) {
  std::string s = species;
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return "*" + s + "*";
}

inline std::string md_power_law(const std::optional<PowerLaw>& fit, std::size_t points) {
  if (!fit)
    return "The power law of Figure 3 cannot be fitted yet: it needs at least 2 species with a top gait (" +
           std::to_string(points) + " so far).";
  return "Power law fitted to the " + std::to_string(fit->points) + " species (Figure 3, least squares in log-log): "
         "l/h = " + md_number(fit->coefficient, "%.3g") + " (u^2/gh)^" + md_number(fit->exponent, "%.3g") +
         "; Alexander's stride law: l/h = 2.3 (u^2/gh)^0.3.";
}

// "3: 15.86, **8.77**, 9.19 (a), -": the top speed of every campaign on the
// row's model, fastest first, the row's own record in bold, a provisional
// one marked (a), one without a good-quality gait "-".
inline std::string same_model_md(const SpeciesRow& s) {
  std::string out = std::to_string(s.same_model.size()) + ":";
  for (std::size_t i = 0; i < s.same_model.size(); ++i) {
    const ReportRecord& r = *s.same_model[i];
    std::string v = r.top ? md_number(r.top->speed_m_s, "%.2f") : "-";
    if (&r == s.record) v = "**" + v + "**";
    if (r.top && !provisional_reason(r).empty()) v += " (a)";
    if (r.top && r.bridging_rounds > 0) v += " (b)";
    out += (i == 0 ? " " : ", ") + v;
  }
  return out;
}

// "*Velociraptor*: 9.32 m/s at 10.52 m (Froude 2.56, experiments/...)":
// the notes' line for Table 1's campaigns at another bar; empty when none.
inline std::string other_bar_note(const std::vector<SpeciesRow>& rows) {
  std::string list;
  for (const SpeciesRow& s : rows)
    for (const ReportRecord* r : s.other_bar)
      list += std::string(list.empty() ? "" : "; ") + md_genus(s.species) + ": " +
              (r->top ? md_number(r->top->speed_m_s, "%.2f") + " m/s" + (provisional_reason(*r).empty() ? "" : " (a)")
                      : no_gait_text(*r)) +
              " at " + md_number(r->good_quality_distance_m, "%.2f") + " m (Froude " + md_number(r->bar_froude, "%.2f") +
              ", " + r->folder + ")";
  if (list.empty()) return "";
  return "- Not in the table: campaigns that count good quality from another distance than the method's 15 m in the "
         "time limit (docs/campaigns.md \"The bar for small animals\"; index.md): " + list + ".\n";
}

inline std::string table1_md(const std::vector<SpeciesRow>& rows, const std::optional<PowerLaw>& fit,
                             std::size_t fit_points) {
  std::string out =
      "| species | mass kg | h m | top speed m/s | campaigns on the model: top speeds m/s | cycle time s | stride m "
      "| l/h | Froude | duty factor | metabolic J/m | net muscle work J/m | CoT J/(kg m) | rounds (good quality) "
      "| evaluations | probes passed | S/D/P | state |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  bool any_provisional = false, any_bridged = false;
  for (const SpeciesRow& s : rows) {
    std::vector<std::string> f{md_genus(s.species), md_number(s.mass_kg, "%.4g"), md_number(s.leg_length_m, "%.3f")};
    const TopGait* g = s.record && s.record->top ? &*s.record->top : nullptr;
    const bool provisional = s.record && !provisional_reason(*s.record).empty();
    const bool bridged = g && s.record->bridging_rounds > 0;
    // The marks of the campaigns-on-the-model list need their notes too.
    for (const ReportRecord* r : s.same_model) {
      any_provisional = any_provisional || (r->top && !provisional_reason(*r).empty());
      any_bridged = any_bridged || (r->top && r->bridging_rounds > 0);
    }
    if (g) f.push_back(md_number(g->speed_m_s, "%.2f") + (provisional ? " (a)" : "") + (bridged ? " (b)" : ""));
    else f.push_back(s.record ? no_gait_text(*s.record) : "no record yet");
    f.push_back(s.record ? same_model_md(s) : "-");
    if (g) {
      f.push_back(md_number(g->cycle_time_s, "%.3f"));
      f.push_back(md_number(g->stride_length_m, "%.2f"));
      f.push_back(md_number(g->relative_stride, "%.2f"));
      f.push_back(md_number(g->froude, "%.2f"));
      f.push_back(md_number(g->duty_factor, "%.2f"));
      f.push_back(s.energy ? md_number(s.energy->metabolic_per_m(), "%.0f") : "-");
      f.push_back(s.energy ? md_number(s.energy->net_work_per_m(), "%.1f") : "-");
      f.push_back(s.energy ? md_number(s.energy->metabolic_per_m() / s.mass_kg, "%.2f") : "-");
    } else {
      f.insert(f.end(), 8, "-");
    }
    if (s.record) {
      const ReportRecord& r = *s.record;
      f.push_back(std::to_string(r.rounds) + " (" + std::to_string(r.good_rounds) + ")");
      f.push_back(md_count(r.evaluations));
      f.push_back(g ? std::to_string(probes_passed(s.probes)) + "/" + std::to_string(s.probes.size()) +
                          (probes_ran(s.probes) < static_cast<int>(s.probes.size())
                               ? " (" + std::to_string(s.probes.size() - probes_ran(s.probes)) + " not run)"
                               : "")
                    : "-");
      std::string sdp;
      for (const char* p : {"SOURCED", "DERIVED", "PLACEHOLDER"})
        sdp += (sdp.empty() ? "" : "/") + (r.provenance.count(p) ? std::to_string(r.provenance.at(p)) : "-");
      f.push_back(sdp);
      f.push_back(state_text(r));
    } else {
      f.insert(f.end(), {"-", "-", "-", "-", "no record yet"});
    }
    out += "|";
    for (const auto& x : f) out += " " + x + " |";
    out += "\n";
  }
  out += "\n";
  if (any_provisional)
    out += "(a) Provisional: the campaign has not ended by its plateau rule (docs/campaigns.md), so its top "
           "speed may still rise.\n\n";
  if (any_bridged)
    out += "(b) Bridged (not the method's procedure): no try of the campaign was good quality, and its first "
           "good-quality gait came from morphing rounds started from its farthest try that stays up at both steps "
           "(docs/campaigns.md \"Bridging\"). Only good-quality rounds count for the top speed, as in every "
           "campaign.\n\n";
  out +=
      "- Gait values are the top-speed round's best as its record states them (re-simulated by the exporting build; "
      "table1.csv holds them unrounded). Speed: mean forward speed of the trunk's centre of mass over whole cycles; "
      "stride = speed x cycle time; Froude = u^2/(g h); duty factor: the fraction of a cycle a foot is loaded, both "
      "feet's mean.\n"
      "- Energies per metre are from a re-simulation of the top gait at an eighth of its finest search step "
      "(table1.csv `energy_dt_s`), over the whole run (from the start, its acceleration included; up to its fall "
      "where it falls at that step, `energy_fall_time_s`) divided by the distance the trunk covered: at the search "
      "step the integration adds energy, and net muscle work reads low or negative (results/README.md \"Step "
      "convergence\"). Net muscle work is the sum of -T dL/dt dt over all muscle-tendon units: concentric minus "
      "eccentric work, negative when the muscles absorb more than they produce. Cost of transport (CoT) = "
      "metabolic energy per metre / body mass.\n"
      "- Campaigns on the model: every record in the results folder (the species' own, seed-spread/, experiments/, "
      "or a variant whose override left the model unchanged) whose tries ran on the same model file as the row's "
      "record, which is in bold: other seeds, other round designs. Each top speed is a good-quality gait of that "
      "model, so the fastest is the best lower bound found; their spread is how much the answer depends on the "
      "search path.\n"
      "- Probes passed: how many of the five robustness re-simulations stay up (half and a quarter of the finest "
      "search step, start speed x0.99 and x1.01, the time limit doubled; docs/report.md, probes-SPECIES.csv).\n"
      "- S/D/P: how many of the top model's inputs are SOURCED, DERIVED or PLACEHOLDER (models/README.md). "
      "PLACEHOLDER values are guesses, each listed with its reason in the model's `<provenance>` and in "
      "placeholders.csv; every row rests on them, so no row is a reproduction of Sellers & Manning 2007.\n"
      "- " + md_power_law(fit, fit_points) + "\n" + other_bar_note(rows);
  return out;
}

}  // namespace strider::cli
