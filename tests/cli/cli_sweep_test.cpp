// `strider sweep`: one campaign per override value, each on a model built
// from the species input with that override, named as its record folder.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/shell_command.hpp"

namespace {

using CmdRun = strider::testing::CommandResult;  // stdout and stderr

CmdRun run(const std::string& command, const char* stderr_to = "&1") {
  return strider::testing::run_shell(command + " 2>" + stderr_to);
}

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class CliSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("strider-sweep-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string strider(const std::string& args) const { return std::string(STRIDER_BIN) + " " + args; }
  std::string db() const { return (dir_ / "s.db").string(); }
  std::filesystem::path dir_;
};

TEST_F(CliSweep, CreatesOneCampaignPerValueOnTheOverriddenModel) {
  const CmdRun r = run(strider("sweep --db " + db() + " --species homo --vary vmax=4,12 --vary extensor-mass-percent=2.5" +
                               " --population 10 --generations 2 --seed 5"),
                     "/dev/null");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, "1\n2\n3\n");
  const CmdRun list = run(strider("campaign list --db " + db() + " --json"));
  ASSERT_EQ(list.status, 0) << list.out;
  for (const char* name : {"homo-vmax-4", "homo-vmax-12", "homo-extensor-mass-percent-2.5"}) {
    EXPECT_NE(list.out.find(std::string("\"name\":\"") + name + "\""), std::string::npos) << name << "\n" << list.out;
    ASSERT_TRUE(std::filesystem::exists(dir_ / (std::string(name) + ".xml"))) << name;
  }
  // The override is PLACEHOLDER provenance, and the model is the one
  // `strider build-model` gives for the same command, byte for byte.
  const std::string model = read(dir_ / "homo-vmax-4.xml");
  EXPECT_NE(model.find("what=\"input vmax_fibre_lengths_per_s = 4\" status=\"PLACEHOLDER\""), std::string::npos);
  const auto hand = dir_ / "hand";
  std::filesystem::create_directories(hand);
  std::filesystem::create_directory_symlink(std::filesystem::path(STRIDER_MODELS_DIR), hand / "models");
  const CmdRun built = run("cd " + hand.string() + " && " +
                           strider("build-model models/species/homo.xml -o homo-vmax-4.xml --vmax 4"));
  ASSERT_EQ(built.status, 0) << built.out;
  EXPECT_TRUE(read(hand / "homo-vmax-4.xml") == model) << "the sweep's model differs from build-model's";
  // A variant differs from the bundled model only through its override.
  EXPECT_NE(model, read(std::filesystem::path(STRIDER_MODELS_DIR) / "homo.xml"));
}

TEST_F(CliSweep, RefusesBadVariantsBeforeCreatingAnything) {
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"--vary vmx=4", "--vary 'vmx=4': expected OVERRIDE=V1[,V2...]"},
           {"--vary vmax=4,x", "--vary vmax: 'x' is not a positive number"},
           {"--vary vmax=-1", "--vary vmax: '-1' is not a positive number"},
           {"--vary vmax=4 --vary vmax=4", "--vary vmax=4 given twice"},
           {"--vary vmax=4 --model m.xml", "--model is set by the sweep"},
           {"", "need --db, --species and at least one --vary"},
       }) {
    const CmdRun r = run(strider("sweep --db " + db() + " --species homo " + c.args));
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
  }
  const CmdRun unknown = run(strider("sweep --db " + db() + " --species nope --vary vmax=4"));
  EXPECT_NE(unknown.status, 0);
  EXPECT_NE(unknown.out.find("no species input for 'nope'"), std::string::npos) << unknown.out;
  EXPECT_FALSE(std::filesystem::exists(db()));
  // A flag campaign create refuses stops the sweep with its message.
  const CmdRun bad = run(strider("sweep --db " + db() + " --species homo --vary vmax=4 --population zero"));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("population"), std::string::npos) << bad.out;
}

}  // namespace
