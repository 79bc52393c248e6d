#pragma once
// The data behind each figure of the report, as CSV: the points plotted,
// exactly as the records hold them, so that scripts/report_figures.py draws
// from these files alone and a test can compare them with the records.
#include <algorithm>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "cli/report_csv.hpp"
#include "cli/report_frames.hpp"
#include "cli/report_probes.hpp"
#include "cli/report_table1.hpp"
#include "common/builder/model_builder.hpp"

namespace strider::cli {

// Living species (Figure 2 marks them apart from the extinct ones).
inline bool extant_species(const std::string& species) {
  static const std::set<std::string> living{"homo", "struthio", "dromaius"};
  return living.count(species) > 0;
}

// Figure 1's frames per cycle and the animation's frame interval (25 fps,
// real time).
inline constexpr int kCycleFrames = 10;
inline constexpr double kAnimationIntervalS = 0.04;

// figure1.csv: one row per species (a panel each; "no record yet" panels
// too), the cycle drawn and the values its label shows.
inline std::string figure1_csv(const std::vector<SpeciesRow>& rows) {
  std::string out = csv_row({"species", "leg_length_m", "top_speed_m_s", "cycle_time_s", "cycle_start_s", "status"});
  for (const SpeciesRow& s : rows) {
    const ReportRecord* r = s.record;
    if (r && r->top) {
      const auto start = last_whole_cycle_start_s(*r->top_model, r->top_run);
      out += csv_row({s.species, csv_number(s.leg_length_m), csv_number(r->top->speed_m_s),
                      csv_number(r->top->cycle_time_s), csv_number(start), csv_text(provisional_reason(*r).empty() ? "" : "provisional")});
    } else {
      out += csv_row({s.species, csv_number(s.leg_length_m), "", "", "", r ? csv_text(no_gait_text(*r)) : "no record yet"});
    }
  }
  return out;
}

inline std::string frame_fields(const StickFrame& f) {
  std::string s = csv_number(f.time_s);
  for (const double v : f.xy) s += "," + csv_number(v);
  return s;
}

// figure1-frames.csv: the stick figures, one row per frame.
inline Result<std::string> figure1_frames_csv(const std::vector<SpeciesRow>& rows) {
  std::string out = "species,frame,time_s," + figure_points_header() + "\n";
  for (const SpeciesRow& s : rows) {
    if (!s.record || !s.record->top) continue;
    const auto frames = cycle_frames(*s.record->top_model, s.record->top_run, kCycleFrames);
    if (!frames.ok()) return Result<std::string>(frames.errors());
    for (std::size_t i = 0; i < frames.value().size(); ++i)
      out += s.species + "," + std::to_string(i) + "," + frame_fields(frames.value()[i]) + "\n";
  }
  return out;
}

// animation-SPECIES.csv: the whole run every kAnimationIntervalS.
inline Result<std::string> animation_csv(const ReportRecord& r) {
  const auto frames = animation_frames(r.top_run, kAnimationIntervalS);
  if (!frames.ok()) return Result<std::string>(frames.errors());
  std::string out = "frame,time_s,speed_m_s," + figure_points_header() + "\n";
  // time_s comes first in frame_fields; speed is put after it.
  for (std::size_t i = 0; i < frames.value().size(); ++i) {
    const AnimationFrame& a = frames.value()[i];
    const std::string fields = frame_fields(a.frame);
    const std::size_t comma = fields.find(',');
    out += std::to_string(i) + "," + fields.substr(0, comma) + "," + csv_number(a.speed_m_s) + fields.substr(comma) + "\n";
  }
  return out;
}

// figure2.csv: top speed against body mass, species with a top gait, and
// the range of top speeds over the species' own record and every other
// campaign on its model that has ended (SpeciesRow::same_model; one still
// running, or stopped early, would widen the range by being unfinished).
inline std::string figure2_csv(const std::vector<SpeciesRow>& rows) {
  std::string out = csv_row({"species", "mass_kg", "top_speed_m_s", "extant", "provisional", "campaigns_in_range",
                             "range_low_m_s", "range_high_m_s"});
  for (const SpeciesRow& s : rows) {
    if (!s.record || !s.record->top) continue;
    double low = s.record->top->speed_m_s, high = low;
    int in_range = 0;
    for (const ReportRecord* r : s.same_model)
      if (r->top && (r == s.record || r->state == "done")) {
        ++in_range;
        low = std::min(low, r->top->speed_m_s);
        high = std::max(high, r->top->speed_m_s);
      }
    out += csv_row({s.species, csv_number(s.mass_kg), csv_number(s.record->top->speed_m_s),
                    extant_species(s.species) ? "1" : "0", provisional_reason(*s.record).empty() ? "0" : "1",
                    std::to_string(in_range), csv_number(low), csv_number(high)});
  }
  return out;
}

// The (Froude, l/h) points of the species with a top gait.
inline std::vector<std::pair<double, double>> figure3_points(const std::vector<SpeciesRow>& rows) {
  std::vector<std::pair<double, double>> p;
  for (const SpeciesRow& s : rows)
    if (s.record && s.record->top) p.emplace_back(s.record->top->froude, s.record->top->relative_stride);
  return p;
}

// figure3.csv: l/h against u^2/(g h); figure3-fit.csv: the power law fitted
// to them (empty coefficient and exponent when it cannot be fitted).
inline std::string figure3_csv(const std::vector<SpeciesRow>& rows) {
  std::string out = csv_row({"species", "froude", "relative_stride", "extant", "provisional"});
  for (const SpeciesRow& s : rows)
    if (s.record && s.record->top)
      out += csv_row({s.species, csv_number(s.record->top->froude), csv_number(s.record->top->relative_stride),
                      extant_species(s.species) ? "1" : "0", provisional_reason(*s.record).empty() ? "0" : "1"});
  return out;
}

inline std::string figure3_fit_csv(const std::optional<PowerLaw>& fit, std::size_t points) {
  return csv_row({"points", "coefficient", "exponent"}) +
         csv_row({std::to_string(points), fit ? csv_number(fit->coefficient) : "", fit ? csv_number(fit->exponent) : ""});
}

// A variant's builder override and value: "vmax-12" -> {"vmax", "12"}
// (strider sweep names its records SPECIES-OVERRIDE-VALUE). A variant that
// names no override keeps its whole name, with no value.
inline std::pair<std::string, std::string> variant_override(const std::string& variant) {
  for (const auto& o : builder::override_names()) {
    const std::string prefix = std::string(o.name) + "-";
    if (variant.size() > prefix.size() && variant.compare(0, prefix.size(), prefix) == 0)
      return {o.name, variant.substr(prefix.size())};
  }
  return {variant, ""};
}

// One bar of Figure 4: a variant record against its species' record (the
// baseline).
struct SensitivityBar {
  const ReportRecord* variant = nullptr;
  const ReportRecord* base = nullptr;  // nothing: no record of the species itself
  std::string parameter, value;        // the builder override and its value
  std::optional<double> base_speed_m_s, speed_m_s, relative_speed;
  std::string status;                  // "ok" or why there is no bar
  bool provisional = false;            // either campaign not at its plateau
};

inline std::vector<SensitivityBar> sensitivity_bars(const std::vector<ReportRecord>& records) {
  std::vector<SensitivityBar> bars;
  for (const ReportRecord& v : records) {
    if (v.variant.empty()) continue;
    SensitivityBar b;
    b.variant = &v;
    for (const ReportRecord& r : records)
      if (r.variant.empty() && r.species == v.species) b.base = &r;
    std::tie(b.parameter, b.value) = variant_override(v.variant);
    if (b.base && b.base->top) b.base_speed_m_s = b.base->top->speed_m_s;
    if (v.top) b.speed_m_s = v.top->speed_m_s;
    b.status = "ok";
    if (!v.top) b.status = no_gait_text(v);
    else if (!b.base) b.status = "no baseline record";
    else if (!b.base->top) b.status = "baseline: " + no_gait_text(*b.base);
    if (b.speed_m_s && b.base_speed_m_s) b.relative_speed = *b.speed_m_s / *b.base_speed_m_s;
    b.provisional = !provisional_reason(v).empty() || (b.base && !provisional_reason(*b.base).empty());
    bars.push_back(std::move(b));
  }
  return bars;
}

// figure4.csv: each variant's bar, with the search it took (rounds,
// evaluations, wall time) and the state its campaign was exported in.
inline std::string figure4_csv(const std::vector<ReportRecord>& records) {
  std::string out = csv_row({"species", "record", "parameter", "value", "baseline_speed_m_s", "speed_m_s",
                             "relative_speed", "status", "provisional", "rounds", "good_quality_rounds",
                             "evaluations", "wall_s", "state"});
  for (const SensitivityBar& b : sensitivity_bars(records)) {
    const ReportRecord& v = *b.variant;
    out += csv_row({v.species, v.folder, csv_text(b.parameter), csv_text(b.value), csv_number(b.base_speed_m_s),
                    csv_number(b.speed_m_s), csv_number(b.relative_speed), csv_text(b.status),
                    b.provisional ? "1" : "0", std::to_string(v.rounds), std::to_string(v.good_rounds),
                    std::to_string(v.evaluations), csv_number(v.wall_s), csv_text(state_text(v))});
  }
  return out;
}

// placeholders.csv: every PLACEHOLDER input of each record's top model (else
// its round-0 model): the values that are guesses, with the reason given.
inline std::string placeholders_csv(const std::vector<ReportRecord>& records) {
  std::string out = csv_row({"record", "species", "what", "note"});
  for (const ReportRecord& r : records)
    for (const auto& p : r.placeholders) out += csv_row({r.folder, r.species, csv_text(p.what), csv_text(p.note)});
  return out;
}

// probes-SPECIES.csv: each probe's outcome.
inline std::string probes_csv(const std::vector<ProbeOutcome>& probes) {
  std::string out = csv_row({"probe", "description", "dt_s", "start_speed_factor", "time_limit_s", "outcome",
                             "distance_m", "fall_time_s", "detail"});
  for (const ProbeOutcome& p : probes) {
    const std::string outcome = !p.ran ? "not run" : p.stayed_up ? "stays up" : "falls";
    out += csv_row({p.spec.name, csv_text(p.spec.description), csv_number(p.dt_s), csv_number(p.spec.start_speed_factor),
                    csv_number(p.time_limit_s), outcome, p.ran ? csv_number(p.distance_m) : "",
                    p.ran && !p.stayed_up ? csv_number(p.fall_time_s) : "", csv_text(p.detail)});
  }
  return out;
}

}  // namespace strider::cli
