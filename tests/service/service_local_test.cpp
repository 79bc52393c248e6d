// strider local end to end: a real strider-server and strider-client on
// loopback, a tiny budget, the best genome re-evaluated bit-identically, and
// no process left behind. Skips when the service executables are not built.
#include <gtest/gtest.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "tests/support/child_process.hpp"
#include "tests/support/shell_command.hpp"

namespace {

using CmdRun = strider::testing::CommandResult;  // stdout and stderr

CmdRun strider(const std::string& args) {
  // Bounded: a hang is a failure (status 124), never a stuck test.
  return strider::testing::run_executable(STRIDER_BIN, args, 90);
}

// Processes whose command line contains `needle` (our children would).
int count_processes(const std::string& needle) {
  int n = 0;
  DIR* d = opendir("/proc");
  if (!d) return 0;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    std::ifstream in(std::string("/proc/") + e->d_name + "/cmdline", std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    if (s.str().find(needle) != std::string::npos) ++n;
  }
  closedir(d);
  return n;
}

std::string line_after(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  if (at == std::string::npos) return "";
  const auto start = at + key.size();
  return text.substr(start, text.find('\n', start) - start);
}

// This process's files `stem`.db (with its -wal and -shm) and `stem`.genome
// in the test temp dir: the database's are removed before the test, all of
// them after it.
struct LocalFiles {
  explicit LocalFiles(const std::string& stem)
      : db(::testing::TempDir() + "/" + stem + "-" + std::to_string(::getpid()) + ".db"),
        genome(::testing::TempDir() + "/" + stem + "-" + std::to_string(::getpid()) + ".genome") {
    remove_db();
  }
  ~LocalFiles() {
    remove_db();
    std::remove(genome.c_str());
  }
  void remove_db() const {
    for (const char* s : {"", "-wal", "-shm"}) std::remove((db + s).c_str());
  }
  const std::string db, genome;
};

// `strider local ARGS` on one thread into `files`.
CmdRun local_into(const LocalFiles& files, const std::string& args) {
  return strider("local " + args + " --threads 1 --db " + files.db + " -o " + files.genome);
}

// `strider local` ran its run to the end, re-simulated the best bit for bit
// and left no server or client behind.
void expect_done_cleanly(const CmdRun& r, const std::string& db) {
  EXPECT_NE(r.out.find("stopping       run done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(bit-identical)"), std::string::npos) << r.out;
  EXPECT_EQ(count_processes(db), 0) << "a server or client is still running";
}

TEST(ServiceLocal, ObjectiveRunEndsWithBitIdenticalBestAndNoProcessesLeft) {
  const LocalFiles files("svc-local");
  const std::string& db = files.db;
  const CmdRun r = local_into(files, "--objective sphere --budget population=16,generations=3");
  ASSERT_EQ(r.status, 0) << r.out;
  expect_done_cleanly(r, db);
  EXPECT_EQ(line_after(r.out, "genome file    "), files.genome);
  EXPECT_TRUE(std::ifstream(files.genome).good());
  // The database is kept and says the run is done after 3 generations.
  const CmdRun list = strider("run list --db " + db + " --json");
  EXPECT_NE(list.out.find("\"state\":\"done\""), std::string::npos) << list.out;
  // Nothing left to resume.
  const CmdRun resume = strider("local --objective sphere --db " + db + " --resume");
  EXPECT_EQ(resume.status, 1);
  EXPECT_NE(resume.out.find("no unfinished run of 'sphere' to resume"), std::string::npos) << resume.out;
}

TEST(ServiceLocal, CmaesObjectiveRunEndsWithABest) {
  const LocalFiles files("svc-local-cmaes");
  const std::string& db = files.db;
  const CmdRun r = local_into(files, "--objective sphere --optimiser cmaes --budget generations=6");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("run 1: cmaes, population 16 (doubled at each restart), up to 6 generations, seed 1"),
            std::string::npos)
      << r.out;
  expect_done_cleanly(r, db);
  const CmdRun list = strider("run list --db " + db + " --json");
  EXPECT_NE(list.out.find("\"state\":\"done\""), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("\"optimiser\":\"cmaes\""), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("\"evaluations\":96"), std::string::npos) << list.out;
  const CmdRun bad = strider("local --objective sphere --optimiser nope");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("strider local: --optimiser 'nope' is not ga or cmaes"), std::string::npos) << bad.out;
}

TEST(ServiceLocal, ModelRunPrintsGait) {
  const CmdRun r = strider(std::string("local --model ") + STRIDER_MODELS_DIR +
                           "/test-biped.xml --budget population=6,generations=2 --threads 2");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"re-simulated   fitness", "bit-identical to the stored result", "speed          ",
                          "cycle time     ", "stride length  ", "l/h            ", "Froude u^2/gh  ", "fell           ",
                          "half step      (0.0005 s): ", "genome file    "})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  const std::string genome = line_after(r.out, "genome file    ");
  EXPECT_TRUE(std::ifstream(genome).good()) << genome;
  std::remove(genome.c_str());
  rmdir(genome.substr(0, genome.rfind('/')).c_str());
}

TEST(ServiceLocal, SigtermStopsEverythingAndLeavesRunPaused) {
  const LocalFiles files("svc-local-term");
  const std::string& db = files.db;
  // A population large enough that the stall stop cannot end the run
  // before the SIGTERM (population 50 stalled within a second).
  const auto local = strider::testing::ChildProcess::spawn(
      {STRIDER_BIN, "local", "--objective", "rastrigin", "--budget", "population=5000,generations=100000", "--threads",
       "1", "--db", db},
      {"/dev/null", "", ""});
  ASSERT_TRUE(local);
  // Wait (bounded) until the server has written its first heartbeat.
  bool started = false;
  for (int i = 0; i < 200 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    started = strider("status --db " + db).out.find("server: running") != std::string::npos;
  }
  ::kill(local->pid(), SIGTERM);  // the process itself: it stops its own children in order
  ASSERT_TRUE(local->wait_for(std::chrono::seconds(15))) << "strider local did not stop within 15 s of SIGTERM";
  ASSERT_TRUE(started) << "the server never reported a heartbeat";
  EXPECT_EQ(local->exit_code(), 128 + SIGTERM) << local->describe_exit();
  EXPECT_EQ(count_processes(db), 0) << "a server or client is still running";
  const CmdRun list = strider("run list --db " + db + " --json");
  EXPECT_NE(list.out.find("\"state\":\"paused\""), std::string::npos) << list.out;
}

}  // namespace
