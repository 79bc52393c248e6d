// Runs the built `strider` binary (path from CMake) and checks output and
// exit status of simulate and model-info.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace {

struct CmdRun {
  int status = -1;
  std::string out;  // stdout and stderr
};

CmdRun run(const std::string& args) {
  const std::string cmd = std::string(STRIDER_BIN) + " " + args + " 2>&1";
  CmdRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

const std::string kModel = std::string("--model ") + STRIDER_MODELS_DIR + "/test-biped.xml";

TEST(CliSimulate, JsonHasAllKeys) {
  const CmdRun r = run("simulate " + kModel + " --random-genome 7 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"fitness", "fell", "fall_time", "distance_m", "speed_m_s", "cycle_time_s",
                          "stride_length_m", "leg_length_m", "relative_stride", "froude",
                          "metabolic_energy_j", "mechanical_energy_j", "fall_reason", "duty_factor",
                          "steps"}) {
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
