// Runs the built `strider` binary (path from CMake) and checks output and
// exit status of simulate and model-info.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/shell_command.hpp"

namespace {

using CmdRun = strider::testing::CommandResult;  // stdout and stderr

// `strider ARGS`, killed after 120 s (status 124): no test hangs.
CmdRun run(const std::string& args) {
  return strider::testing::run_executable(STRIDER_BIN, args);
}

const std::string kModel = std::string("--model ") + STRIDER_MODELS_DIR + "/test-biped.xml";

TEST(CliSimulate, JsonHasAllKeys) {
  const CmdRun r = run("simulate " + kModel + " --random-genome 7 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"fitness", "fell", "fall_time", "distance_m", "speed_m_s", "cycle_time_s",
                          "stride_length_m", "leg_length_m", "relative_stride", "froude",
                          "metabolic_energy_j", "mechanical_energy_j", "fall_reason", "duty_factor",
                          "steps", "cost_of_transport_j_kg_m", "dt_s"}) {
    EXPECT_NE(r.out.find(std::string("\"") + key + "\":"), std::string::npos) << key << "\n" << r.out;
  }
}

TEST(CliSimulate, SameSeedSameOutput) {
  EXPECT_EQ(run("simulate " + kModel + " --random-genome 5 --json").out,
            run("simulate " + kModel + " --random-genome 5 --json").out);
}

TEST(CliSimulate, GenomeFileAndKinematics) {
  const std::string kin = ::testing::TempDir() + "/kin.csv";
  const CmdRun r = run("simulate " + kModel + " --genome " + STRIDER_MODELS_DIR +
                    "/test-biped.genome --kinematics " + kin);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("fitness"), std::string::npos);
  std::ifstream in(kin);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("time_s,hip_left_x,hip_left_y,", 0), 0u) << header;
}

TEST(CliSimulate, BadInputsExitNonZero) {
  struct Case {
    std::string args, message;
  };
  const std::string bad_genome = ::testing::TempDir() + "/bad.genome";
  { std::ofstream(bad_genome) << "0.6 0.5\n"; }
  for (const Case& c : std::initializer_list<Case>{
           {"simulate", "--model is required"},
           {"simulate " + kModel, "give exactly one of --genome and --random-genome"},
           {"simulate " + kModel + " --random-genome", "flag --random-genome needs a value"},
           {"simulate " + kModel + " --random-genome -3", "--random-genome '-3' is not a seed"},
           {"simulate " + kModel + " --random-genome 99999999999999999999999", "is not a seed"},
           {"simulate " + kModel + " --random-genome 1 --bogus", "unknown flag '--bogus'"},
           {"simulate " + kModel + " --random-genome 1 --random-genome 2", "flag --random-genome given twice"},
           {"simulate " + kModel + " --random-genome 1 stray", "unexpected argument 'stray'"},
           {"simulate --model /nonexistent.xml --random-genome 1", "/nonexistent.xml"},
           {"simulate " + kModel + " --genome /nonexistent.genome", "/nonexistent.genome: cannot open genome file"},
           {"simulate " + kModel + " --genome " + bad_genome, "genome has 2 genes; the model needs 61"},
           {"simulate " + kModel + " --random-genome 1 --dt 0", "--dt '0' is not a time step"},
           {"model-info", "--model is required"},
           {"model-info --model", "flag --model needs a value"},
           {"model-info --model /nonexistent.xml", "/nonexistent.xml"},
           {"model-info --model " + bad_genome, bad_genome},
       }) {
    const CmdRun r = run(c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.status, -1) << c.args;  // exited, no crash
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(CliModelInfo, JsonKeys) {
  const CmdRun r = run("model-info " + kModel + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"hash", "total_mass_kg", "leg_length_m", "genes", "segments", "muscles",
                          "provenance"})
    EXPECT_NE(r.out.find(std::string("\"") + key + "\":"), std::string::npos) << key;
  EXPECT_NE(r.out.find("\"genes\":61"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"total_mass_kg\":74.8"), std::string::npos) << r.out;
}

}  // namespace

namespace {

std::string test_biped_text() {
  std::ifstream in(std::string(STRIDER_MODELS_DIR) + "/test-biped.xml", std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string write_variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = test_biped_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = ::testing::TempDir() + "/" + name + ".xml";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Physically extreme models that used to run for ever or abort inside ODE
// (exit 134) give a clear error, exit 1, well within the time bound.
TEST(CliSimulate, PhysicallyExtremeModelsGiveAClearErrorNotAHangOrACrash) {
  struct Case {
    std::string name, from, to, message;
  };
  for (const Case& c : std::initializer_list<Case>{
           {"tiny-step", "dt_s=\"1e-4\"", "dt_s=\"1e-12\"",
            "world attribute 'dt_s': implausible: the number of steps per evaluation"},
           {"feather-trunk", "mass_kg=\"50.7144\"", "mass_kg=\"1e-30\"",
            "segment 'trunk' attribute 'mass_kg': implausible: the segment's share of the total mass is"},
           {"strong-muscle", "stress_pa=\"300000\"", "stress_pa=\"3e12\"", "implausible: fmax x fibre_length_m / total mass"},
           {"huge-wrap", "radius_m=\"0.06\"", "radius_m=\"1000\"", "attribute 'radius_m': implausible: radius_m / leg length"},
           {"long-run", "time_limit_s=\"3\"", "time_limit_s=\"1e9\"", "world attribute 'time_limit_s': implausible"},
       }) {
    const std::string path = write_variant(c.name, c.from, c.to);
    for (const std::string& command : {"model-info --model " + path, "simulate --model " + path + " --random-genome 1"}) {
      const CmdRun direct = run(command);
      EXPECT_EQ(direct.status, 1) << command << "\n" << direct.out;
      EXPECT_NE(direct.out.find(path + ":"), std::string::npos) << direct.out;
      EXPECT_NE(direct.out.find(c.message), std::string::npos) << command << "\n" << direct.out;
    }
  }
  // A step given on the command line is bounded too.
  const CmdRun r = run("simulate " + kModel + " --random-genome 1 --dt 1e-9");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("would simulate 3e+09 steps"), std::string::npos) << r.out;
}

}  // namespace
