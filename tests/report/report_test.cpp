// `strider report` on a fixture of real campaign records (tests/report/
// records, made by make_fixtures.py): the expected files exist, table1.csv
// and the figures' data hold the records' numbers exactly, the stick figures
// are the record's trajectory, a regeneration is byte-identical, and an
// edited record is refused. The figures are drawn too (python3-matplotlib).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/report_figure_data.hpp"
#include "cli/report_frames.hpp"
#include "cli/report_record.hpp"
#include "cli/report_table1.hpp"
#include "common/genome/genome_file.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"
#include "tests/support/shell_command.hpp"

namespace strider {
namespace {

namespace fs = std::filesystem;
const std::string kRecords = STRIDER_REPORT_RECORDS;

using CmdRun = strider::testing::CommandResult;  // stdout and stderr

CmdRun run(const std::string& args) { return strider::testing::run_executable(STRIDER_BIN, args); }

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A CSV file as rows of named fields (quoted fields may hold commas).
using Row = std::map<std::string, std::string>;
std::vector<Row> read_csv(const fs::path& path) {
  std::vector<std::vector<std::string>> lines;
  const std::string text = read(path);
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      lines.push_back(fields);
      fields.assign(1, "");
    } else {
      fields.back() += c;
    }
  }
  std::vector<Row> rows;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    Row r;
    for (std::size_t i = 0; i < lines[0].size() && i < lines[k].size(); ++i) r[lines[0][i]] = lines[k][i];
    EXPECT_EQ(lines[k].size(), lines[0].size()) << path << " line " << k + 1;
    rows.push_back(r);
  }
  return rows;
}

const Row* find_row(const std::vector<Row>& rows, const std::string& key, const std::string& value) {
  for (const Row& r : rows)
    if (r.count(key) && r.at(key) == value) return &r;
  return nullptr;
}

// A CSV number read back: the same double the record holds, or the test fails.
double number(const Row& r, const std::string& key) {
  EXPECT_TRUE(r.count(key) && !r.at(key).empty()) << "no value for " << key;
  return r.count(key) ? std::strtod(r.at(key).c_str(), nullptr) : 0.0;
}

nlohmann::json record(const std::string& name) { return nlohmann::json::parse(read(kRecords + "/" + name + "/campaign.json")); }

nlohmann::json top_metrics(const nlohmann::json& c) {
  for (const auto& r : c["rounds"])
    if (r["round"] == c["top_round"]) return r["resimulated"];
  throw std::runtime_error("no top round");
}

// A folder of this process's own (ctest runs each test in its own process, in parallel).
std::string temp_dir(const std::string& name) {
  return ::testing::TempDir() + "/strider-" + name + "-" + std::to_string(::getpid());
}

// The tables and data, made once per process (about 2 s; the figures are
// drawn by ReportFigures only, as drawing takes tens of seconds).
class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::string(temp_dir("report"));
    fs::remove_all(*out_);
    result_ = new CmdRun(run("report --results " + kRecords + " -o " + *out_ + " --no-figures"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*out_);
    delete out_;
    delete result_;
  }
  void SetUp() override { ASSERT_EQ(result_->status, 0) << result_->out; }
  static std::string* out_;
  static CmdRun* result_;
};
std::string* Report::out_ = nullptr;
CmdRun* Report::result_ = nullptr;

TEST(ReportFigures, WritesEveryFileAndDrawsEveryFigure) {
  const std::string out = temp_dir("report-figures");
  fs::remove_all(out);
  const CmdRun r = run("report --results " + kRecords + " -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* f : {"table1.md", "table1.csv", "index.md", "figure1.csv", "figure1-frames.csv", "figure2.csv",
                        "figure3.csv", "figure3-fit.csv", "figure4.csv", "probes-homo.csv", "animation-homo.csv",
                        "placeholders.csv", "figure1.png", "figure1.svg", "figure2.png", "figure2.svg", "figure3.png", "figure3.svg",
                        "figure4.png", "figure4.svg", "homo.gif"})
    EXPECT_GT(fs::exists(out + "/" + f) ? fs::file_size(out + "/" + f) : 0u, 0u) << f;
  EXPECT_EQ(read(out + "/figure1.png").substr(1, 3), "PNG");
  EXPECT_EQ(read(out + "/homo.gif").substr(0, 6), "GIF89a");
  // Variants get no table row, animation or probes of their own.
  EXPECT_FALSE(fs::exists(out + "/homo-fixture-round0.gif"));
  EXPECT_FALSE(fs::exists(out + "/probes-homo-fixture-round0.csv"));
  const std::string index = read(out + "/index.md");
  for (const char* link : {"(table1.csv)", "(figure1.png)", "(figure2.png)", "(figure3.png)", "(figure4.png)",
                           "(homo.gif)", "(probes-homo.csv)"})
    EXPECT_NE(index.find(link), std::string::npos) << link;
  EXPECT_NE(index.find(read(out + "/table1.md")), std::string::npos) << "index.md embeds Table 1";
  fs::remove_all(out);
}

TEST_F(Report, Table1HoldsTheRecordsNumbersExactly) {
  const auto rows = read_csv(*out_ + "/table1.csv");
  ASSERT_EQ(rows.size(), 8u) << "one row per bundled species";
  for (const Row& r : rows)
    if (r.at("species") != "homo") {
      EXPECT_EQ(r.at("state"), "no record yet") << r.at("species");
    }
  const Row* homo = find_row(rows, "species", "homo");
  ASSERT_NE(homo, nullptr);
  const nlohmann::json c = record("homo");
  const nlohmann::json m = top_metrics(c);
  const std::pair<const char*, const char*> fields[] = {
      {"top_speed_m_s", "speed_m_s"},        {"cycle_time_s", "cycle_time_s"}, {"stride_length_m", "stride_length_m"},
      {"relative_stride", "relative_stride"}, {"froude", "froude"},             {"duty_factor", "duty_factor"},
      {"distance_m", "distance_m"},          {"leg_length_m", "leg_length_m"},
      {"metabolic_energy_j", "metabolic_energy_j"}, {"mechanical_energy_j", "mechanical_energy_j"}};
  for (const auto& [column, field] : fields)
    EXPECT_EQ(number(*homo, column), m[field].get<double>()) << column;
  const auto model = load_model_file(kRecords + "/homo/top.xml");
  ASSERT_TRUE(model.ok());
  EXPECT_EQ(number(*homo, "mass_kg"), model.value().total_mass_kg);
  // Energies per metre are the top gait's at an eighth of its finest search step, alone.
  const auto top_model = load_model_file(kRecords + "/homo/top.xml");
  const auto top_genes = genome::load_genome_file(kRecords + "/homo/top.genome");
  ASSERT_TRUE(top_model.ok() && top_genes.ok());
  sim::EvaluationOptions fine;
  fine.dt_s = top_model.value().evaluation.finest_dt_s(top_model.value().world.dt_s) / 8;
  fine.step_factors = {1.0};
  fine.start_speed_factors = {1.0};
  const auto e = sim::evaluate(top_model.value(), top_genes.value(), fine);
  ASSERT_TRUE(e.ok());
  EXPECT_EQ(number(*homo, "energy_dt_s"), fine.dt_s);
  EXPECT_LT(fine.dt_s, m["dt_s"].get<double>()) << "finer than the reported run";
  EXPECT_EQ(number(*homo, "energy_distance_m"), e.value().distance_m);
  EXPECT_EQ(number(*homo, "energy_fall_time_s"), e.value().fell ? e.value().fall_time_s : 0.0);
  const double per_m = e.value().metabolic_energy_j / e.value().distance_m;
  EXPECT_EQ(number(*homo, "metabolic_energy_per_m_j_m"), per_m);
  EXPECT_EQ(number(*homo, "net_muscle_work_per_m_j_m"), e.value().mechanical_energy_j / e.value().distance_m);
  EXPECT_EQ(number(*homo, "cost_of_transport_j_kg_m"), per_m / model.value().total_mass_kg);
  EXPECT_EQ(homo->at("top_round"), std::to_string(c["top_round"].get<int>()));
  EXPECT_EQ(homo->at("rounds"), std::to_string(c["rounds"].size()));
  int good = 0;
  for (const auto& r : c["rounds"]) good += r["good_quality"] == true ? 1 : 0;
  EXPECT_EQ(homo->at("good_quality_rounds"), std::to_string(good));
  EXPECT_EQ(homo->at("evaluations"), std::to_string(c["evaluations"].get<long long>()));
  EXPECT_EQ(homo->at("sourced"), std::to_string(c["top_model_provenance"]["SOURCED"].get<int>()));
  EXPECT_EQ(homo->at("derived"), std::to_string(c["top_model_provenance"]["DERIVED"].get<int>()));
  EXPECT_EQ(homo->at("placeholder"), std::to_string(c["top_model_provenance"]["PLACEHOLDER"].get<int>()));
  EXPECT_EQ(homo->at("state"), c["state"].get<std::string>());
  EXPECT_FALSE(homo->at("provisional").empty()) << "a running campaign's speed is provisional";
  // The probes' count is their CSV's.
  const auto probes = read_csv(*out_ + "/probes-homo.csv");
  ASSERT_EQ(probes.size(), cli::probe_specs().size());
  int up = 0;
  for (const Row& p : probes) up += p.at("outcome") == "stays up" ? 1 : 0;
  EXPECT_EQ(homo->at("probes_passed"), std::to_string(up));
  EXPECT_EQ(homo->at("probes_run"), "5");
  // The record's own half-step check is the first probe.
  EXPECT_EQ(probes[0].at("outcome") == "falls", m["half_step"]["fell"].get<bool>());
  EXPECT_EQ(number(probes[0], "dt_s"), m["half_step"]["dt_s"].get<double>());
  // Every PLACEHOLDER input of the top model is listed.
  const auto placeholders = read_csv(*out_ + "/placeholders.csv");
  std::size_t listed = 0;
  for (const Row& p : placeholders) listed += p.at("record") == "homo" ? 1 : 0;
  EXPECT_EQ(listed, c["top_model_provenance"]["PLACEHOLDER"].get<std::size_t>());
  EXPECT_NE(find_row(placeholders, "what", "input segment_density_kg_m3 = 1000"), nullptr);
  // homo-fixture-round0's tries ran on the same model: two campaigns on it, homo the faster.
  EXPECT_EQ(homo->at("campaigns_on_model"), "2");
  EXPECT_EQ(number(*homo, "fastest_on_model_m_s"), m["speed_m_s"].get<double>());
  EXPECT_EQ(homo->at("fastest_on_model_record"), "homo");
  const std::string md = read(*out_ + "/table1.md");
  EXPECT_NE(md.find("| *Homo* | 71 | 0.994 | 8.92 (a) | 2: **8.92** (a), 5.04 (a) |"), std::string::npos) << md;
  EXPECT_NE(md.find("cannot be fitted yet"), std::string::npos) << "one point: no power law";
}

TEST_F(Report, FigureDataAreTheRecordsPoints) {
  const nlohmann::json m = top_metrics(record("homo"));
  const auto f2 = read_csv(*out_ + "/figure2.csv");
  ASSERT_EQ(f2.size(), 1u);
  EXPECT_EQ(number(f2[0], "top_speed_m_s"), m["speed_m_s"].get<double>());
  EXPECT_EQ(f2[0].at("extant"), "1");
  const auto f3 = read_csv(*out_ + "/figure3.csv");
  ASSERT_EQ(f3.size(), 1u);
  EXPECT_EQ(number(f3[0], "froude"), m["froude"].get<double>());
  EXPECT_EQ(number(f3[0], "relative_stride"), m["relative_stride"].get<double>());
  const auto fit = read_csv(*out_ + "/figure3-fit.csv");
  ASSERT_EQ(fit.size(), 1u);
  EXPECT_EQ(fit[0].at("points"), "1");
  EXPECT_EQ(fit[0].at("coefficient"), "");

  const auto f4 = read_csv(*out_ + "/figure4.csv");
  ASSERT_EQ(f4.size(), 2u);
  const Row* r0 = find_row(f4, "record", "homo-fixture-round0");
  const Row* none = find_row(f4, "record", "homo-fixture-nogait");
  ASSERT_TRUE(r0 && none);
  const double v0 = top_metrics(record("homo-fixture-round0"))["speed_m_s"].get<double>();
  EXPECT_EQ(number(*r0, "speed_m_s"), v0);
  EXPECT_EQ(number(*r0, "baseline_speed_m_s"), m["speed_m_s"].get<double>());
  EXPECT_EQ(number(*r0, "relative_speed"), v0 / m["speed_m_s"].get<double>());
  EXPECT_EQ(r0->at("status"), "ok");
  EXPECT_EQ(none->at("speed_m_s"), "");
  EXPECT_EQ(none->at("status"), "no good-quality gait yet in 1 try");
  // Each bar carries the search its record spent, as the record states it.
  for (const char* name : {"homo-fixture-round0", "homo-fixture-nogait"}) {
    const nlohmann::json c = record(name);
    const Row& row = *find_row(f4, "record", name);
    EXPECT_EQ(row.at("evaluations"), std::to_string(c["evaluations"].get<long long>())) << name;
    EXPECT_EQ(row.at("rounds"), std::to_string(c["rounds"].size())) << name;
    EXPECT_EQ(number(row, "wall_s"), c["wall_s"].get<double>()) << name;
    EXPECT_EQ(row.at("state").substr(0, c["state"].get<std::string>().size()), c["state"].get<std::string>()) << name;
  }
  // index.md lists the same bars, a campaign that has not ended as cut by budget.
  const std::string index = read(*out_ + "/index.md");
  const auto section = index.find("## Figure 4"), end = index.find("## Animations");
  ASSERT_TRUE(section != std::string::npos && end != std::string::npos);
  const std::string figure4 = index.substr(section, end - section);
  EXPECT_NE(figure4.find("| species | variant |"), std::string::npos) << "no sensitivity table under Figure 4";
  for (const char* name : {"homo-fixture-round0", "homo-fixture-nogait"})
    EXPECT_NE(figure4.find(cli::md_count(record(name)["evaluations"].get<long long>()) + " |"), std::string::npos) << name;
  EXPECT_NE(figure4.find("cut by budget (running): provisional"), std::string::npos);
}

// The animation's frames are rows of the record's own trajectory
// (top-kinematics.csv, every 10 ms); Figure 1's frames are the re-simulated
// run's, within its last whole cycle.
TEST_F(Report, StickFiguresAreTheRecordsTrajectory) {
  const auto kin = read_csv(kRecords + "/homo/top-kinematics.csv");
  const auto anim = read_csv(*out_ + "/animation-homo.csv");
  ASSERT_GT(anim.size(), 50u);
  std::size_t matched = 0;
  for (const Row& a : anim) {
    const double t = number(a, "time_s");
    const Row* k = nullptr;
    for (const Row& row : kin)
      if (std::abs(number(row, "time_s") - t) < 1e-9) k = &row;
    ASSERT_NE(k, nullptr) << "no trajectory row at t = " << t;
    for (const auto& p : cli::figure_points())
      for (const char* axis : {"_x", "_y"}) EXPECT_EQ(number(a, p + axis), number(*k, p + axis)) << p << axis << " t " << t;
    ++matched;
  }
  EXPECT_EQ(matched, anim.size());

  const auto frames = read_csv(*out_ + "/figure1-frames.csv");
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(cli::kCycleFrames));
  const auto model = load_model_file(kRecords + "/homo/top.xml");
  const auto genes = genome::load_genome_file(kRecords + "/homo/top.genome");
  ASSERT_TRUE(model.ok() && genes.ok());
  sim::EvaluationOptions o;
  o.kinematics_interval_s = model.value().evaluation.finest_dt_s(model.value().world.dt_s);
  const auto e = sim::evaluate(model.value(), genes.value(), o);
  ASSERT_TRUE(e.ok());
  const auto start = cli::last_whole_cycle_start_s(model.value(), e.value());
  ASSERT_TRUE(start);
  const double cycle = e.value().cycle_time_s;
  EXPECT_LE(*start + cycle, e.value().duration_s + e.value().dt_s) << "a whole cycle";
  EXPECT_GT(*start + 2 * cycle, e.value().duration_s) << "the last one";
  const auto cols = cli::figure_point_columns(e.value().kinematics);
  ASSERT_TRUE(cols.ok());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double t = number(frames[i], "time_s");
    EXPECT_NEAR(t, *start + cycle * static_cast<double>(i) / cli::kCycleFrames, e.value().dt_s / 2 + 1e-12) << i;
    const auto& f = e.value().kinematics.frames[cli::nearest_frame(e.value().kinematics, t)];
    EXPECT_EQ(f.time_s, t);
    for (std::size_t p = 0; p < cli::figure_points().size(); ++p) {
      EXPECT_EQ(number(frames[i], cli::figure_points()[p] + "_x"), f.values[cols.value()[p]]);
      EXPECT_EQ(number(frames[i], cli::figure_points()[p] + "_y"), f.values[cols.value()[p] + 1]);
    }
  }
}

TEST_F(Report, RegeneratesByteIdentically) {
  const std::string again = temp_dir("report-again");
  fs::remove_all(again);
  const CmdRun r = run("report --results " + kRecords + " -o " + again + " --no-figures");
  ASSERT_EQ(r.status, 0) << r.out;
  std::size_t compared = 0;
  for (const auto& e : fs::directory_iterator(again)) {
    EXPECT_EQ(read(e.path()), read(*out_ + "/" + e.path().filename().string())) << e.path().filename();
    ++compared;
  }
  EXPECT_GE(compared, 11u);
  EXPECT_FALSE(fs::exists(again + "/figure1.png")) << "--no-figures draws nothing";
  fs::remove_all(again);
}

TEST(ReportInputs, AnEditedRecordIsRefused) {
  const std::string results = temp_dir("report-edited");
  fs::remove_all(results);
  fs::create_directories(results);
  fs::copy(kRecords + "/homo", results + "/homo", fs::copy_options::recursive);
  { std::ofstream(results + "/homo/rounds/round-01.xml", std::ios::app) << " "; }
  const CmdRun r = run("report --results " + results + " -o " + results + "/out --no-figures");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("round-01.xml"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(results + "/out/table1.csv")) << "nothing written from a bad record";
}

// Records one level down (seed-spread/, experiments/) are other campaigns:
// Table 1 lists the top speed of each whose tries ran on the row's model,
// fastest first; one that fails the import checks is left out, with its
// reason, and does not stop the report; one named after no species is skipped.
TEST(ReportInputs, OtherCampaignsOnTheModelAreListedBesideTheSpeciesOwn) {
  const std::string results = temp_dir("report-others");
  fs::remove_all(results);
  fs::create_directories(results + "/seed-spread");
  fs::create_directories(results + "/experiments");
  fs::copy(kRecords + "/homo-fixture-round0", results + "/homo", fs::copy_options::recursive);
  fs::copy(kRecords + "/homo", results + "/seed-spread/homo-seed-9", fs::copy_options::recursive);
  fs::copy(kRecords + "/homo-fixture-nogait", results + "/seed-spread/homo-seed-10", fs::copy_options::recursive);
  fs::copy(kRecords + "/homo", results + "/experiments/homo-edited", fs::copy_options::recursive);
  { std::ofstream(results + "/experiments/homo-edited/rounds/round-01.xml", std::ios::app) << " "; }
  fs::copy(kRecords + "/homo", results + "/experiments/bench", fs::copy_options::recursive);
  const CmdRun r = run("report --results " + results + "/ -o " + results + "/out --no-figures");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("leaving out " + results + "/experiments/homo-edited: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("round-01.xml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("skipping " + results + "/experiments/bench"), std::string::npos) << r.out;

  const auto rows = read_csv(results + "/out/table1.csv");
  const Row* homo = find_row(rows, "species", "homo");
  ASSERT_NE(homo, nullptr);
  EXPECT_EQ(number(*homo, "top_speed_m_s"), top_metrics(record("homo-fixture-round0"))["speed_m_s"].get<double>())
      << "the row is the species' own record";
  EXPECT_EQ(homo->at("campaigns_on_model"), "2") << "homo-seed-10's tries ran on another model";
  EXPECT_EQ(number(*homo, "fastest_on_model_m_s"), top_metrics(record("homo"))["speed_m_s"].get<double>());
  EXPECT_EQ(homo->at("fastest_on_model_record"), "seed-spread/homo-seed-9");
  const std::string md = read(results + "/out/table1.md");
  EXPECT_NE(md.find("| 5.04 (a) | 2: 8.92 (a), **5.04** (a) |"), std::string::npos) << md;
  const std::string index = read(results + "/out/index.md");
  EXPECT_NE(index.find("| *Homo* | seed-spread/homo-seed-9 | 1 | "), std::string::npos) << index;
  EXPECT_NE(index.find("| seed-spread/homo-seed-10 | homo | seed-10 |"), std::string::npos) << "listed as read";
  EXPECT_NE(index.find("- experiments/homo-edited: "), std::string::npos) << index;
  fs::remove_all(results);
}

// A campaign judged by another bar than the method's 15 m answers another
// question: it is listed apart, never as a species' row or a variant's bar.
TEST(ReportInputs, ACampaignAtAnotherBarIsListedApartAndNeverTheSpeciesRow) {
  const std::string results = temp_dir("report-bar");
  fs::remove_all(results);
  fs::create_directories(results + "/experiments");
  fs::copy(kRecords + "/experiments/velociraptor-bar-10.52", results + "/experiments/velociraptor-bar-10.52",
           fs::copy_options::recursive);
  const CmdRun r = run("report --results " + results + " -o " + results + "/out --no-figures");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto speed = top_metrics(record("experiments/velociraptor-bar-10.52"))["speed_m_s"].get<double>();
  char speed_text[32];
  std::snprintf(speed_text, sizeof speed_text, "%.2f", speed);
  const Row* velociraptor = find_row(read_csv(results + "/out/table1.csv"), "species", "velociraptor");
  ASSERT_NE(velociraptor, nullptr);
  EXPECT_EQ(velociraptor->at("state"), "no record yet") << "not the species' row";
  const std::string md = read(results + "/out/table1.md");
  EXPECT_NE(md.find("*Velociraptor*: " + std::string(speed_text) + " m/s at 10.52 m (Froude 2.56, "
                    "experiments/velociraptor-bar-10.52)"),
            std::string::npos)
      << md;
  const std::string index = read(results + "/out/index.md");
  EXPECT_NE(index.find("## Campaigns at another bar"), std::string::npos) << index;
  EXPECT_NE(index.find("| *Velociraptor* | experiments/velociraptor-bar-10.52 | 10.52 m in 3 s (Froude 2.56) |"),
            std::string::npos)
      << index;
  // As the species' own record it would stand in Table 1 for the method's answer: refused.
  fs::create_directories(results + "/velociraptor");
  fs::copy(kRecords + "/experiments/velociraptor-bar-10.52", results + "/velociraptor", fs::copy_options::recursive);
  const CmdRun own = run("report --results " + results + " -o " + results + "/out2 --no-figures");
  EXPECT_NE(own.status, 0);
  EXPECT_NE(own.out.find("its model counts good quality from 10.52 m, not the method's 15 m"), std::string::npos)
      << own.out;
  fs::remove_all(results);
}

// A campaign whose first good-quality gait came from bridging rounds (not
// the method's procedure) is the species' row, its top speed marked (b).
TEST(ReportInputs, ABridgedCampaignIsMarkedInTableOne) {
  const std::string results = temp_dir("report-bridged");
  fs::remove_all(results);
  fs::create_directories(results);
  fs::copy(kRecords + "/experiments/velociraptor-bridged", results + "/velociraptor", fs::copy_options::recursive);
  fs::copy(kRecords + "/homo", results + "/homo", fs::copy_options::recursive);
  const CmdRun r = run("report --results " + results + " -o " + results + "/out --no-figures");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rows = read_csv(results + "/out/table1.csv");
  const Row* velociraptor = find_row(rows, "species", "velociraptor");
  const Row* homo = find_row(rows, "species", "homo");
  ASSERT_NE(velociraptor, nullptr);
  ASSERT_NE(homo, nullptr);
  EXPECT_EQ(velociraptor->at("bridging_rounds"), "1");
  EXPECT_EQ(homo->at("bridging_rounds"), "0");
  const auto speed = top_metrics(record("experiments/velociraptor-bridged"))["speed_m_s"].get<double>();
  char speed_text[32];
  std::snprintf(speed_text, sizeof speed_text, "%.2f", speed);
  const std::string md = read(results + "/out/table1.md");
  const auto row = md.find("| *Velociraptor* | 20 | 0.489 | " + std::string(speed_text));
  ASSERT_NE(row, std::string::npos) << md;
  const std::string top_cell = md.substr(row, md.find(" | 1: ", row) - row);  // up to "campaigns on the model"
  EXPECT_NE(top_cell.find(" (b)"), std::string::npos) << top_cell;
  EXPECT_NE(md.find("(b) Bridged (not the method's procedure)"), std::string::npos) << md;
  fs::remove_all(results + "/velociraptor");
  const CmdRun plain = run("report --results " + results + " -o " + results + "/out2 --no-figures");
  ASSERT_EQ(plain.status, 0) << plain.out;
  EXPECT_EQ(read(results + "/out2/table1.md").find("(b)"), std::string::npos) << "no note without a bridged record";
  fs::remove_all(results);
}

TEST(ReportInputs, MissingResultsAndUnknownFoldersAreReported) {
  const CmdRun missing = run("report --results /nonexistent -o /tmp/x --no-figures");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.out.find("is not a directory"), std::string::npos) << missing.out;
  EXPECT_NE(run("report -o /tmp/x").out.find("--results is required"), std::string::npos);
  // A folder named after no species is skipped with a warning; no record: eight "no record yet" rows.
  const std::string results = temp_dir("report-unknown");
  fs::remove_all(results);
  fs::create_directories(results + "/bench");
  fs::copy(kRecords + "/homo/campaign.json", results + "/bench/campaign.json");
  const CmdRun r = run("report --results " + results + " -o " + results + "/out --no-figures");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("skipping " + results + "/bench"), std::string::npos) << r.out;
  const auto rows = read_csv(results + "/out/table1.csv");
  ASSERT_EQ(rows.size(), 8u);
  for (const Row& row : rows) EXPECT_EQ(row.at("state"), "no record yet");
}

TEST(ReportHelpers, PowerLawFit) {
  std::vector<std::pair<double, double>> p;
  for (const double f : {0.5, 2.0, 9.0}) p.emplace_back(f, 1.7 * std::pow(f, 0.35));
  const auto fit = cli::fit_power_law(p);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->coefficient, 1.7, 1e-12);
  EXPECT_NEAR(fit->exponent, 0.35, 1e-12);
  EXPECT_EQ(fit->points, 3u);
  EXPECT_FALSE(cli::fit_power_law({{2.0, 3.0}}));
  EXPECT_FALSE(cli::fit_power_law({{2.0, 3.0}, {2.0, 4.0}})) << "one Froude number: no slope";
}

TEST(ReportHelpers, RecordFolderNames) {
  const std::vector<std::string> species{"homo", "tyrannosaurus"};
  EXPECT_EQ(cli::split_record_folder("homo", species), std::make_pair(std::string("homo"), std::string()));
  EXPECT_EQ(cli::split_record_folder("tyrannosaurus-extensor-mass-percent-2.5", species),
            std::make_pair(std::string("tyrannosaurus"), std::string("extensor-mass-percent-2.5")));
  EXPECT_FALSE(cli::split_record_folder("bench-search", species));
  EXPECT_FALSE(cli::split_record_folder("homo-", species));
  EXPECT_EQ(cli::variant_override("extensor-mass-percent-2.5"),
            std::make_pair(std::string("extensor-mass-percent"), std::string("2.5")));
  EXPECT_EQ(cli::variant_override("vmax-12"), std::make_pair(std::string("vmax"), std::string("12")));
  EXPECT_EQ(cli::variant_override("fixture-round0"), std::make_pair(std::string("fixture-round0"), std::string()));
}

// Campaigns on one model: fastest first, a record without a gait last, one
// on another model not among them; Figure 2's range spans the row's own
// record and the ended campaigns only.
TEST(ReportHelpers, CampaignsOnTheModelAndFigure2sRange) {
  const auto campaign = [](const std::string& folder, const std::string& hash, const std::string& state,
                           std::optional<double> speed) {
    cli::ReportRecord r;
    r.folder = folder;
    r.species = "homo";
    r.tries_model_hash = hash;
    r.state = state;
    if (speed) {
      r.top.emplace();
      r.top->speed_m_s = *speed;
    }
    return r;
  };
  const cli::ReportRecord own = campaign("homo", "aa", "running", 7.0),
                          ended_fast = campaign("seed-spread/homo-seed-2", "aa", "done", 9.0),
                          ended_slow = campaign("experiments/homo-x", "aa", "done", 5.0),
                          running_slower = campaign("experiments/homo-y", "aa", "running", 3.0),
                          no_gait = campaign("seed-spread/homo-seed-3", "aa", "done", std::nullopt),
                          other_model = campaign("homo-vmax-12", "bb", "done", 20.0);
  const std::vector<const cli::ReportRecord*> all{&running_slower, &no_gait, &own, &other_model, &ended_slow,
                                                  &ended_fast};
  cli::SpeciesRow row;
  row.species = "homo";
  row.mass_kg = 71;
  row.record = &own;
  row.same_model = cli::campaigns_on_model(own, all);
  ASSERT_EQ(row.same_model.size(), 5u);
  EXPECT_EQ(row.same_model[0], &ended_fast);
  EXPECT_EQ(row.same_model[1], &own);
  EXPECT_EQ(row.same_model[2], &ended_slow);
  EXPECT_EQ(row.same_model[3], &running_slower);
  EXPECT_EQ(row.same_model[4], &no_gait);
  EXPECT_EQ(cli::same_model_md(row), "5: 9.00, **7.00** (a), 5.00, 3.00 (a), -");

  const std::string csv = cli::figure2_csv({row});
  const std::string line = csv.substr(csv.find('\n') + 1);
  EXPECT_EQ(line, "homo,71,7,1,1,3,5,9\n") << "the running 3.00 m/s campaign is outside the range";
}

TEST(ReportHelpers, CsvFields) {
  EXPECT_EQ(cli::csv_text("a, b"), "\"a, b\"");
  EXPECT_EQ(cli::csv_text("say \"x\""), "\"say \"\"x\"\"\"");
  EXPECT_EQ(cli::csv_text("plain"), "plain");
  EXPECT_EQ(cli::csv_number(20.0), "20");
  EXPECT_EQ(cli::csv_number(std::nullopt), "");
  for (const double v : {0.1, 1.0 / 3.0, 8.917382987681938, -257.6988731239532, 1e-300})
    EXPECT_EQ(std::strtod(cli::csv_number(v).c_str(), nullptr), v);
}

}  // namespace
}  // namespace strider
