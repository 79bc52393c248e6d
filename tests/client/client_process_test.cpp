// The strider-client executable as a process: exit statuses, the refused
// token message, SIGTERM, an unreachable server, models and evaluations
// that would kill it. Every wait is bounded; a
// child still running at the end is killed.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/core/sha256.hpp"
#include "common/sim/evaluation.hpp"
#include "tests/client/bad_models.hpp"
#include "tests/client/fake_server.hpp"
#include "tests/client/session_script.hpp"
#include "tests/client/test_models.hpp"

extern char** environ;

namespace strider::client {
namespace {

using namespace std::chrono_literals;
using testing::FakeServer;

class ClientProcess {
 public:
  // `exe`: the release client, or the test build with fault injection.
  explicit ClientProcess(std::vector<std::string> args, const char* exe = STRIDER_CLIENT_EXE) {
    static int counter = 0;
    stderr_path_ = ::testing::TempDir() + "/client-stderr-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
    std::vector<char*> argv;
    args.insert(args.begin(), exe);
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, stderr_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~ClientProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  void signal(int sig) { kill(pid_, sig); }
  // The exit status, or -1 if it has not exited within the timeout.
  int wait(std::chrono::milliseconds timeout = 10s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(10ms);
    }
    return -1;
  }
  std::string stderr_text() const {
    std::ifstream in(stderr_path_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  std::string stderr_path_;
};

std::string token_file(const std::string& token) {
  const std::string path = ::testing::TempDir() + "/client-token-" + std::to_string(getpid());
  std::ofstream(path) << token << "\n";
  return path;
}

TEST(ClientProcess, RefusedTokenExitsWithStatus3AndSaysSo) {
  FakeServer server;
  ClientProcess p({"--connect", "127.0.0.1:" + std::to_string(server.port()), "--token-file",
                   token_file("0123456789abcdef-wrong"), "--threads", "1", "--client-id", "proc-test"});
  ASSERT_TRUE(p.started());
  auto peer = server.accept();
  ASSERT_TRUE(peer);
  auto hs = peer->handshake("0123456789abcdef-right", "token does not match");
  ASSERT_TRUE(hs) << peer->error();
  EXPECT_FALSE(hs->mac_ok);
  EXPECT_EQ(hs->hello.client_id, "proc-test");
  EXPECT_EQ(p.wait(), 3);
  EXPECT_NE(p.stderr_text().find("strider-client: the server refused the token: token does not match\n"),
            std::string::npos)
      << p.stderr_text();
}

TEST(ClientProcess, SigtermSendsGoodbyeAndExits0) {
  FakeServer server;
  ClientProcess p({"--connect", "127.0.0.1:" + std::to_string(server.port()), "--threads", "1"});
  ASSERT_TRUE(p.started());
  std::unique_ptr<testing::FakePeer> peer;
  ASSERT_TRUE(testing::accept_handshaken(server, peer));
  ASSERT_TRUE(peer->expect<protocol::WorkRequest>()) << peer->error();
  peer->send(protocol::NoWork{60000});
  p.signal(SIGTERM);
  EXPECT_TRUE(peer->expect<protocol::Goodbye>()) << peer->error();
  peer->close();
  EXPECT_EQ(p.wait(), 0);
}

TEST(ClientProcess, UnreachableServerIsRetriedWithBackOffAndLogged) {
  std::uint16_t port = 0;
  {
    FakeServer closed;  // a port nobody listens on once this is gone
    port = closed.port();
  }
  ClientProcess p({"--connect", "127.0.0.1:" + std::to_string(port), "--threads", "1", "--backoff-initial-ms",
                   "50", "--backoff-max-ms", "200", "--exit-when-idle", "1"});
  ASSERT_TRUE(p.started());
  EXPECT_EQ(p.wait(), 0);
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("strider-client: cannot reach 127.0.0.1:" + std::to_string(port) +
                     " (attempt 1): Connection refused; retrying in 0."),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("(attempt 2)"), std::string::npos) << err;
}

TEST(ClientProcess, BadCommandLineExits2) {
  ClientProcess p({"--threads", "zero"});
  ASSERT_TRUE(p.started());
  EXPECT_EQ(p.wait(), 2);
  EXPECT_NE(p.stderr_text().find("strider-client: option '--threads': expects a whole number from 1 to 4096, got 'zero'"),
            std::string::npos)
      << p.stderr_text();
}

// The release client has no fault injection: each flag is an unknown option
// (the test build, strider-client-faults, takes them).
TEST(ClientProcess, ReleaseClientHasNoFaultInjectionFlags) {
  for (const std::vector<std::string>& flag :
       {std::vector<std::string>{"--corrupt-fitness"}, {"--abort-evaluations"}, {"--eval-delay-ms", "10"}}) {
    std::vector<std::string> args = {"--connect", "127.0.0.1:1"};
    args.insert(args.end(), flag.begin(), flag.end());
    ClientProcess p(args);
    ASSERT_TRUE(p.started());
    EXPECT_EQ(p.wait(), 2) << flag[0];
    EXPECT_NE(p.stderr_text().find("strider-client: option '" + flag[0] + "': unknown option (see --help)"),
              std::string::npos)
        << p.stderr_text();
  }
}

// A server sends models that each would hang or abort a client without
// the plausibility limits: every item comes back as an error naming the
// limit, and the same process then evaluates a good model exactly.
TEST(ClientProcess, SurvivesPhysicallyAbsurdModels) {
  FakeServer server;
  ClientProcess p({"--connect", "127.0.0.1:" + std::to_string(server.port()), "--threads", "1", "--batch", "1"});
  ASSERT_TRUE(p.started());
  std::unique_ptr<testing::FakePeer> peer;
  ASSERT_TRUE(testing::accept_handshaken(server, peer));
  testing::Observed seen;
  testing::Answers answers;
  const auto bad = testing::bad_models();
  const std::string good_text = testing::short_biped_text();
  answers.models[sha256_hex(good_text)] = good_text;
  for (const auto& b : bad) answers.models[sha256_hex(b.text)] = b.text;
  const auto genome = testing::random_biped_genome(5);
  std::uint64_t id = 1;
  for (const auto& b : bad) {
    peer->send(testing::lease(id, sha256_hex(b.text), {{id, genome}}));
    ASSERT_TRUE(testing::pump(*peer, seen, answers, [&] { return seen.results.count(id) == 1; })) << b.what << ": " << peer->error();
    const protocol::ResultItem& r = seen.results.at(id);
    EXPECT_EQ(r.status, protocol::EvaluationStatus::kError) << b.what;
    EXPECT_NE(r.error_text.find(b.diagnostic), std::string::npos) << b.what << ": " << r.error_text;
    ++id;
  }
  peer->send(testing::lease(id, sha256_hex(good_text), {{id, genome}}));
  ASSERT_TRUE(testing::pump(*peer, seen, answers, [&] { return seen.results.count(id) == 1; })) << peer->error();
  const auto expected = sim::evaluate(testing::short_biped(), genome).value();
  EXPECT_EQ(seen.results.at(id).status, protocol::EvaluationStatus::kOk) << seen.results.at(id).error_text;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(seen.results.at(id).fitness), std::bit_cast<std::uint64_t>(expected.fitness));
  EXPECT_EQ(p.wait(50ms), -1) << "the client is gone: " << p.stderr_text();
  p.signal(SIGTERM);
  ASSERT_TRUE(testing::pump(*peer, seen, answers, [&] { return seen.goodbye; })) << peer->error();
  EXPECT_EQ(p.wait(), 0);
  // Its last line says how busy the server kept it: every item counted, a
  // share of its wall time between 0 and 100 %.
  const std::string said = "evaluated " + std::to_string(bad.size() + 1) + " genomes; threads busy ";
  const auto at = p.stderr_text().find(said);
  ASSERT_NE(at, std::string::npos) << p.stderr_text();
  const double busy_percent = std::stod(p.stderr_text().substr(at + said.size()));
  EXPECT_GE(busy_percent, 0.0);
  EXPECT_LE(busy_percent, 100.0);
}

// Every simulation aborts in its child (test-only fault injection): each is
// an error item saying so, and the client keeps working.
TEST(ClientProcess, AnEvaluationThatCrashesIsAnErrorItemNotADeadClient) {
  FakeServer server;
  ClientProcess p({"--connect", "127.0.0.1:" + std::to_string(server.port()), "--threads", "2", "--batch", "2",
                   "--abort-evaluations"},
                  STRIDER_CLIENT_FAULTS_EXE);
  ASSERT_TRUE(p.started());
  std::unique_ptr<testing::FakePeer> peer;
  ASSERT_TRUE(testing::accept_handshaken(server, peer));
  testing::Observed seen;
  testing::Answers answers;
  const std::string text = testing::short_biped_text();
  answers.models[sha256_hex(text)] = text;
  peer->send(testing::lease(1, sha256_hex(text), {{1, testing::random_biped_genome(1)}, {2, testing::random_biped_genome(2)}}));
  ASSERT_TRUE(testing::pump(*peer, seen, answers, [&] { return seen.results.size() == 2; })) << peer->error();
  for (std::uint64_t id : {1, 2}) {
    EXPECT_EQ(seen.results.at(id).status, protocol::EvaluationStatus::kError);
    EXPECT_EQ(seen.results.at(id).error_text,
              "evaluation of individual " + std::to_string(id) + " crashed (signal 6, Aborted); the client carries on");
  }
  // The same client still evaluates (a synthetic objective runs in-process).
  const std::string sphere = "objective:sphere";
  answers.models[sha256_hex(sphere)] = sphere;
  peer->send(testing::lease(2, sha256_hex(sphere), {{3, testing::random_synthetic_genome(3)}}));
  ASSERT_TRUE(testing::pump(*peer, seen, answers, [&] { return seen.results.count(3) == 1; })) << peer->error();
  EXPECT_EQ(seen.results.at(3).status, protocol::EvaluationStatus::kOk);
  EXPECT_EQ(p.wait(50ms), -1) << p.stderr_text();
  p.signal(SIGTERM);
  ASSERT_TRUE(testing::pump(*peer, seen, answers, [&] { return seen.goodbye; })) << peer->error();
  EXPECT_EQ(p.wait(), 0);
}

}  // namespace
}  // namespace strider::client
