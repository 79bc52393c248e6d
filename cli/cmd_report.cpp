// strider report: Table 1, the data of Figures 1-4, the robustness probes
// and the animations' frames from the campaign records in a results folder,
// then the figures drawn by scripts/report_figures.py (docs/report.md).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/install_paths.hpp"
#include "cli/report_figure_data.hpp"
#include "cli/report_probes.hpp"
#include "cli/report_record.hpp"
#include "cli/report_table1.hpp"
#include "cli/service_db.hpp"
#include "common/model/model_loader.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage =
    "usage: strider report --results DIR -o OUT [--no-figures]\n"
    "  Reads every campaign record DIR/NAME/campaign.json (NAME a bundled species, or\n"
    "  SPECIES-OVERRIDE-VALUE for a sensitivity variant; folders without campaign.json are\n"
    "  skipped) and DIR/GROUP/NAME/campaign.json (other campaigns, e.g. seed-spread/: Table 1\n"
    "  lists the top speed of each on the same model as a species' own; one failing the checks\n"
    "  is left out, with its reason), checks it as `strider campaign import` does, re-simulates\n"
    "  each top gait, its five robustness probes and a run at an eighth of its search step for\n"
    "  the energies, and writes to OUT: table1.md, table1.csv, index.md, the figures'\n"
    "  data (figure1.csv, figure1-frames.csv, figure2.csv, figure3.csv, figure3-fit.csv,\n"
    "  figure4.csv), probes-SPECIES.csv, animation-SPECIES.csv and placeholders.csv; then draws\n"
    "  figure1-4 (.png, .svg) and SPECIES.gif with /usr/bin/python3 scripts/report_figures.py\n"
    "  (python3-matplotlib; docs/report.md).\n"
    "  --no-figures  write the tables and data only\n";

constexpr const char* kPython = "/usr/bin/python3";
constexpr const char* kFigureScript = "report_figures.py";

constexpr CommandErrors kErrors{"report"};
int fail(const std::string& message, int status = 2) { return kErrors.fail(message, status); }

int fail_diagnostics(const Diagnostics& errors) { return kErrors.fail_diagnostics(errors); }

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  return static_cast<bool>(out);
}

// The bundled species (models/*.xml but the test model), sorted.
std::vector<std::string> bundled_species(const std::string& models_dir) {
  std::vector<std::string> s;
  for (const auto& e : std::filesystem::directory_iterator(models_dir))
    if (e.path().extension() == ".xml" && e.path().stem() != "test-biped") s.push_back(e.path().stem().string());
  std::sort(s.begin(), s.end());
  return s;
}

// DIR's subfolders holding a campaign.json, sorted.
std::vector<std::string> record_folders(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_directory() && std::filesystem::exists(e.path() / "campaign.json")) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// GROUP/NAME for every record one level down, in a DIR/GROUP that is not a
// record itself, sorted.
std::vector<std::string> grouped_record_folders(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_directory() && !std::filesystem::exists(e.path() / "campaign.json"))
      for (const std::string& name : record_folders(e.path().string()))
        out.push_back(e.path().filename().string() + "/" + name);
  std::sort(out.begin(), out.end());
  return out;
}

// Runs /usr/bin/python3 SCRIPT OUT; its exit status (127: could not start).
int run_python(const std::string& script, const std::string& out_dir) {
  const pid_t pid = ::fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    ::execl(kPython, kPython, script.c_str(), out_dir.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

// Figure 4's bars as a table: how far each variant's campaign got, so a bar
// cut by budget reads as such, with the search it was given.
std::string figure4_table_md(const std::vector<ReportRecord>& records) {
  const auto bars = sensitivity_bars(records);
  if (bars.empty()) return "";
  std::string s =
      "| species | variant | top speed m/s | of the baseline | campaign | rounds (good quality) | evaluations | "
      "wall h |\n|---|---|---|---|---|---|---|---|\n";
  for (const SensitivityBar& b : bars) {
    const ReportRecord& v = *b.variant;
    std::string campaign;
    if (v.state == "done" || v.state == "cancelled")
      campaign = v.top ? "ended: " + v.outcome.value_or(v.state) : b.status;
    else
      campaign = "cut by budget (" + v.state + "): provisional";
    if (b.base && !provisional_reason(*b.base).empty()) campaign += "; the baseline is provisional";
    s += "| " + md_genus(v.species) + " | " + b.parameter + " " + b.value + " | " +
         (b.speed_m_s ? md_number(*b.speed_m_s, "%.2f") : std::string("-")) + " | " +
         (b.relative_speed ? md_number(*b.relative_speed, "%.2f") : std::string("-")) + " | " + campaign + " | " +
         std::to_string(v.rounds) + " (" + std::to_string(v.good_rounds) + ") | " + md_count(v.evaluations) + " | " +
         md_number(v.wall_s / 3600, "%.2f") + " |\n";
  }
  return s + "\n";
}

// Every campaign on each species' model, as Table 1's column counts them.
std::string same_model_table_md(const std::vector<SpeciesRow>& rows) {
  std::string s =
      "| species | record | seed | morphing rounds by | state | rounds (good quality) | evaluations | "
      "top speed m/s |\n|---|---|---|---|---|---|---|---|\n";
  for (const SpeciesRow& row : rows)
    for (const ReportRecord* r : row.same_model)
      s += "| " + md_genus(row.species) + " | " + (r == row.record ? "**" + r->folder + "**" : r->folder) + " | " +
           std::to_string(r->seed) + " | " + r->morph_design + " | " + state_text(*r) + " | " +
           std::to_string(r->rounds) + " (" + std::to_string(r->good_rounds) + ") | " + md_count(r->evaluations) +
           " | " + (r->top ? md_number(r->top->speed_m_s, "%.2f") : no_gait_text(*r)) + " |\n";
  return s;
}

// The campaigns whose model sets another bar than the method's 15 m
// (SpeciesRow::other_bar; docs/campaigns.md "The bar for small animals"):
// answers to another question, so listed apart from Table 1, each top gait
// with its probes (run here, as Table 1's are). Empty when there is none.
std::string other_bar_md(const std::vector<SpeciesRow>& species_rows) {
  std::string rows;
  for (const SpeciesRow& s : species_rows)
    for (const ReportRecord* r : s.other_bar) {
      std::string probes = "-";
      if (r->top) {
        const auto p = run_probes(*r->top_model, r->top_genes);
        probes = std::to_string(probes_passed(p)) + "/" + std::to_string(p.size());
      }
      rows += "| " + md_genus(r->species) + " | " + r->folder + " | " + md_number(r->good_quality_distance_m, "%.2f") +
              " m in " + md_number(r->time_limit_s, "%g") + " s (Froude " + md_number(r->bar_froude, "%.2f") + ") | " +
              state_text(*r) + " | " + std::to_string(r->rounds) + " (" + std::to_string(r->good_rounds) + ") | " +
              md_count(r->evaluations) + " | " + (r->top ? md_number(r->top->speed_m_s, "%.2f") : no_gait_text(*r)) +
              " | " + (r->top ? md_number(r->top->froude, "%.2f") : std::string("-")) + " | " + probes + " |\n";
    }
  if (rows.empty()) return "";
  return "## Campaigns at another bar\n\n"
         "Campaigns whose model counts a run as good quality from another distance than the method's 15 m "
         "(`--good-quality-distance`, docs/campaigns.md \"The bar for small animals\"). They answer another question "
         "than Table 1 (how fast the model runs once a gait that reaches that bar is found), so they are not rows of "
         "Table 1 (its notes name them) and not in the figures.\n\n"
         "| species | record | bar | state | rounds (good quality) | evaluations | top speed m/s | Froude | "
         "probes passed |\n|---|---|---|---|---|---|---|---|---|\n" + rows + "\n";
}

std::string index_md(const std::vector<SpeciesRow>& rows, const std::vector<ReportRecord>& records,
                     const std::vector<ReportRecord>& others,
                     const std::vector<std::pair<std::string, std::string>>& not_read, const std::string& table1) {
  std::string s =
      "# Strider report\n\n"
      "Made by `strider report --results results/ -o report/` from the campaign records in results/ "
      "(docs/report.md says what each output is and how it is made). Every value comes from a record that "
      "re-simulates bit for bit on the build that made this report.\n\n"
      "## Table 1\n\n" + table1 + "\nData: [table1.csv](table1.csv) (unrounded).\n\n"
      "## Campaigns on each species' model\n\n"
      "The records Table 1's column \"campaigns on the model\" counts: every campaign whose tries ran on the same "
      "model file as the species' own record (in bold), fastest first. They differ in seed or in how their "
      "morphing rounds searched; each top speed is a good-quality gait of the same model.\n\n" +
      same_model_table_md(rows) + "\n" + other_bar_md(rows) +
      "## Figure 1: one stride of each species' top gait\n\n"
      "![Figure 1](figure1.png)\n\n"
      "Stick figures of the last whole cycle of each top gait, " + std::to_string(kCycleFrames) +
      " frames evenly spaced in time, drawn where the animal was (x relative to the cycle's start) and scaled "
      "by leg length h; colour runs from the first frame (dark) to the last (light), the left leg solid, the right "
      "leg faint. [SVG](figure1.svg); data: "
      "[figure1.csv](figure1.csv), [figure1-frames.csv](figure1-frames.csv).\n\n"
      "## Figure 2: top speed against body mass\n\n"
      "![Figure 2](figure2.png)\n\n[SVG](figure2.svg); data: [figure2.csv](figure2.csv).\n\n"
      "## Figure 3: relative stride length against Froude number\n\n"
      "![Figure 3](figure3.png)\n\n[SVG](figure3.svg); data: [figure3.csv](figure3.csv), "
      "[figure3-fit.csv](figure3-fit.csv).\n\n"
      "## Figure 4: sensitivity\n\n"
      "![Figure 4](figure4.png)\n\n"
      "Top speed of each sensitivity variant (results/SPECIES-OVERRIDE-VALUE/, its override recorded as PLACEHOLDER "
      "provenance) relative to its species' own record. [SVG](figure4.svg); data: [figure4.csv](figure4.csv).\n\n" +
      figure4_table_md(records) + "## Animations\n\n";
  bool any = false;
  for (const SpeciesRow& r : rows) {
    if (!r.record || !r.record->top) continue;
    any = true;
    s += "- " + md_genus(r.species) + ": [" + r.species + ".gif](" + r.species + ".gif) (data: [animation-" +
         r.species + ".csv](animation-" + r.species + ".csv))\n";
  }
  if (!any) s += "No species has a top gait yet.\n";
  s += "\nThe whole top run in real time (25 frames per second), the camera following the trunk; the speed "
       "written on it is the trunk's mean over the cycle before each frame.\n\n"
       "## Probes\n\n"
       "Each top gait re-simulated from its start with one change it was not searched for; a probe passes when "
       "the run stays up for its whole time limit.\n\n| species |";
  for (const ProbeSpec& p : probe_specs()) s += " " + p.description + " |";
  s += " data |\n|---|";
  for (std::size_t i = 0; i < probe_specs().size(); ++i) s += "---|";
  s += "---|\n";
  for (const SpeciesRow& r : rows) {
    if (!r.record || !r.record->top) continue;
    s += "| " + md_genus(r.species) + " |";
    for (const ProbeOutcome& p : r.probes)
      s += std::string(" ") + (!p.ran ? "not run" : p.stayed_up ? "stays up" : "falls at " +
                               md_number(p.fall_time_s, "%.2f") + " s") + " (" +
           md_number(p.dt_s * 1000, "%g") + " ms) |";
    s += " [probes-" + r.species + ".csv](probes-" + r.species + ".csv) |\n";
  }
  s += "\n## Placeholder inputs\n\nThe values each record's model takes without a source (PLACEHOLDER provenance, "
       "models/README.md), with the reasons given in [placeholders.csv](placeholders.csv):\n\n";
  for (const ReportRecord& r : records) {
    std::string what;
    for (const auto& p : r.placeholders) {
      std::string w = p.what.rfind("input ", 0) == 0 ? p.what.substr(6) : p.what;
      what += (what.empty() ? "" : "; ") + w;
    }
    s += "- " + r.folder + " (" + std::to_string(r.placeholders.size()) + "): " + (what.empty() ? "none" : what) + "\n";
  }
  s += "\n## Records read\n\n| record | species | variant | state | rounds (good quality) | evaluations | top speed m/s |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const auto* list : {&records, &others})
    for (const ReportRecord& r : *list)
      s += "| " + r.folder + " | " + r.species + " | " + (r.variant.empty() ? "-" : r.variant) + " | " +
           state_text(r) + " | " + std::to_string(r.rounds) + " (" + std::to_string(r.good_rounds) + ") | " +
           md_count(r.evaluations) + " | " + (r.top ? md_number(r.top->speed_m_s, "%.2f") : no_gait_text(r)) + " |\n";
  if (!not_read.empty()) {
    s += "\nLeft out, as they fail the checks of `strider campaign import` on this build:\n\n";
    for (const auto& [folder, why] : not_read) s += "- " + folder + ": " + why + "\n";
  }
  return s;
}

int run(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--results", "-o"}, {"--help", "--no-figures"}});
  if (auto stop = check_usage(a, kUsage, {"--results", "-o"}, kErrors)) return *stop;
  const auto started = std::chrono::steady_clock::now();
  const std::string out = *a.value("-o");
  std::string results = *a.value("--results");
  while (results.size() > 1 && results.back() == '/') results.pop_back();  // "results/" names records results/NAME
  if (!std::filesystem::is_directory(results)) return fail("--results '" + results + "' is not a directory");

  const std::string exe = executable_dir();
  std::string models_dir;
  for (const auto& d : models_dir_candidates(exe))
    if (std::filesystem::exists(d + "/homo.xml")) {
      models_dir = d;
      break;
    }
  if (models_dir.empty()) return fail("cannot find the bundled models; looked in " + joined(models_dir_candidates(exe)));
  const std::vector<std::string> species = bundled_species(models_dir);
  std::string script;
  if (!a.has("--no-figures")) {
    const auto found = first_existing(script_candidates(exe, kFigureScript));
    if (!found) return fail(std::string("cannot find ") + kFigureScript + "; looked for " +
                            joined(script_candidates(exe, kFigureScript)));
    if (::access(kPython, X_OK) != 0)
      return fail(std::string("the figures need ") + kPython + " with python3-matplotlib, python3-numpy and "
                  "python3-pil (bash scripts/install-deps.sh), or use --no-figures");
    script = *found;
  }

  // Records, in folder order: DIR/NAME (a species' own, or a sensitivity
  // variant), whose failing the checks stops the report, and DIR/GROUP/NAME
  // (other campaigns, e.g. seed-spread/ and experiments/), which only
  // Table 1's "campaigns on the model" and the records' lists read; one of
  // those that fails is left out and listed with its reason (experiments/
  // keeps records made under earlier rules).
  std::vector<ReportRecord> records, others;
  std::vector<std::pair<std::string, std::string>> not_read;  // folder, why
  Diagnostics errors;
  const auto read_records = [&](const std::vector<std::string>& folders, std::vector<ReportRecord>& into,
                                bool required) {
    for (const std::string& d : folders) {
      const std::string name = std::filesystem::path(d).filename().string();
      if (!split_record_folder(name, species)) {
        std::fprintf(stderr, "strider report: skipping %s/%s: not a species (%s) or SPECIES-OVERRIDE-VALUE\n",
                     results.c_str(), d.c_str(), joined(species).c_str());
        continue;
      }
      std::fprintf(stderr, "strider report: reading %s/%s\n", results.c_str(), d.c_str());
      auto r = read_report_record(results + "/" + d, name, species);
      if (!r.ok() && !required) {
        std::fprintf(stderr, "strider report: leaving out %s/%s: %s\n", results.c_str(), d.c_str(),
                     to_string(r.errors()).c_str());
        not_read.emplace_back(d, to_string(r.errors()));
        continue;
      }
      if (!r.ok()) {
        errors = r.errors();
        return false;
      }
      // Table 1 and Figure 4 are the method's answer: a species' or a
      // variant's record must have been judged by the method's bar.
      if (required && r.value().good_quality_distance_m != kMethodGoodQualityDistanceM) {
        errors = {Diagnostic{results + "/" + d, 0, "", "",
                             "its model counts good quality from " + exact_number(r.value().good_quality_distance_m) +
                                 " m, not the method's 15 m: a campaign at another bar belongs in a group folder "
                                 "(e.g. results/experiments/" + d + "-bar-...)"}};
        return false;
      }
      r.value().folder = d;
      into.push_back(std::move(r).value());
    }
    return true;
  };
  if (!read_records(record_folders(results), records, true) ||
      !read_records(grouped_record_folders(results), others, false))
    return fail_diagnostics(errors);
  std::vector<const ReportRecord*> every_record;
  for (const auto* list : {&records, &others})
    for (const ReportRecord& r : *list) every_record.push_back(&r);

  // One row per bundled species, lightest first.
  std::vector<SpeciesRow> rows;
  for (const std::string& s : species) {
    SpeciesRow row;
    row.species = s;
    for (const ReportRecord& r : records)
      if (r.species == s && r.variant.empty()) row.record = &r;
    row.other_bar = campaigns_at_other_bar(s, every_record);
    if (row.record) {
      row.same_model = campaigns_on_model(*row.record, every_record);
      row.mass_kg = row.record->mass_kg;
      row.leg_length_m = row.record->leg_length_m;
      if (row.record->top) {
        row.probes = run_probes(*row.record->top_model, row.record->top_genes);
        auto energy = run_energy(*row.record->top_model, row.record->top_genes);
        if (!energy.ok()) return fail_diagnostics(energy.errors());
        row.energy = energy.value();
      }
    } else {
      const auto m = load_model_file(models_dir + "/" + s + ".xml");
      if (!m.ok()) return fail_diagnostics(m.errors());
      row.mass_kg = m.value().total_mass_kg;
      row.leg_length_m = m.value().leg_length_m;
    }
    rows.push_back(std::move(row));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const SpeciesRow& x, const SpeciesRow& y) { return x.mass_kg < y.mass_kg; });

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return fail("cannot create '" + out + "': " + ec.message());
  const auto points = figure3_points(rows);
  const auto fit = fit_power_law(points);
  const std::string table1 = table1_md(rows, fit, points.size());
  auto frames = figure1_frames_csv(rows);
  if (!frames.ok()) return fail_diagnostics(frames.errors());
  std::vector<std::pair<std::string, std::string>> files{
      {"table1.csv", table1_csv(rows)},       {"table1.md", table1},
      {"figure1.csv", figure1_csv(rows)},     {"figure1-frames.csv", frames.value()},
      {"figure2.csv", figure2_csv(rows)},     {"figure3.csv", figure3_csv(rows)},
      {"figure3-fit.csv", figure3_fit_csv(fit, points.size())},
      {"figure4.csv", figure4_csv(records)},  {"placeholders.csv", placeholders_csv(records)},
      {"index.md", index_md(rows, records, others, not_read, table1)}};
  for (const SpeciesRow& r : rows) {
    if (!r.record || !r.record->top) continue;
    auto anim = animation_csv(*r.record);
    if (!anim.ok()) return fail_diagnostics(anim.errors());
    files.emplace_back("animation-" + r.species + ".csv", anim.value());
    files.emplace_back("probes-" + r.species + ".csv", probes_csv(r.probes));
  }
  for (const auto& [name, text] : files)
    if (!write_file(out + "/" + name, text)) return fail("cannot write " + out + "/" + name);

  if (!script.empty()) {
    const int status = run_python(script, out);
    if (status != 0)
      return fail(std::string(kPython) + " " + script + " " + out + " failed (exit status " + std::to_string(status) +
                  "); it needs python3-matplotlib, python3-numpy and python3-pil (bash scripts/install-deps.sh)");
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("report written to %s: %zu record(s), %zu of %zu species with a top gait, %.1f s\n", out.c_str(),
              records.size(), points.size(), species.size(), seconds);
  return 0;
}

const bool kRegistered =
    register_command({"report", "Table 1, Figures 1-4, probes and animations from the campaign records", &run});

}  // namespace
}  // namespace strider::cli
