// Several hosts: the server in one network namespace, two clients in two
// others, each joined by a veth pair to a bridge in the server's namespace,
// on a private /24 that exists only inside these namespaces (nothing is
// sent anywhere else). Needs root and iproute2; skips otherwise.
//
//   strider-test-PID-N-server: br0 10.231.57.1/24, veth sa0 + sb0 enslaved
//   strider-test-PID-N-a:      sa1 10.231.57.2/24
//   strider-test-PID-N-b:      sb1 10.231.57.3/24
#include <fstream>

#include "tests/integration/integration_fixture.hpp"

namespace strider::integration {
namespace {

const std::string kToken = "netns-test-token-0123456789abcdef";
const std::string kServerIp = "10.231.57.1";

std::string find_ip() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

// Creates the three namespaces and their links; deletes them (and with them
// every veth and the bridge) on destruction.
class NetnsLab {
 public:
  NetnsLab(std::string ip, std::string dir) : ip_(std::move(ip)), dir_(std::move(dir)) {
    static int lab = 0;  // one per test; names unique within this process too
    const std::string prefix = "strider-test-" + std::to_string(::getpid()) + "-" + std::to_string(++lab);
    server = prefix + "-server";
    a = prefix + "-a";
    b = prefix + "-b";
    for (const auto* ns : {&server, &a, &b}) {
      if (!ip_cmd({"netns", "add", *ns})) return;
      created_.push_back(*ns);
    }
    const bool ok = ip_cmd({"-n", server, "link", "add", "br0", "type", "bridge"}) &&
                    ip_cmd({"-n", server, "addr", "add", kServerIp + "/24", "dev", "br0"}) &&
                    ip_cmd({"-n", server, "link", "set", "br0", "up"}) &&
                    ip_cmd({"-n", server, "link", "set", "lo", "up"}) && join(a, "sa", "10.231.57.2") &&
                    join(b, "sb", "10.231.57.3");
    ready_ = ok;
  }
  ~NetnsLab() {
    for (const auto& ns : created_) ip_cmd({"netns", "del", ns});
  }
  bool ready() const { return ready_; }
  const std::string& error() const { return error_; }

  // ip -n NS link set DEV up|down
  bool set_link(const std::string& ns, const std::string& dev, bool up) {
    return ip_cmd({"-n", ns, "link", "set", dev, up ? "up" : "down"});
  }

  std::string server, a, b;

 private:
  // veth pair NAME0 (server side, on the bridge) / NAME1 (in `ns`, with `addr`).
  bool join(const std::string& ns, const std::string& name, const std::string& addr) {
    return ip_cmd({"-n", server, "link", "add", name + "0", "type", "veth", "peer", "name", name + "1", "netns", ns}) &&
           ip_cmd({"-n", server, "link", "set", name + "0", "master", "br0"}) &&
           ip_cmd({"-n", server, "link", "set", name + "0", "up"}) &&
           ip_cmd({"-n", ns, "addr", "add", addr + "/24", "dev", name + "1"}) &&
           ip_cmd({"-n", ns, "link", "set", name + "1", "up"}) && ip_cmd({"-n", ns, "link", "set", "lo", "up"});
  }
  bool ip_cmd(std::vector<std::string> args) {
    args.insert(args.begin(), ip_);
    const auto r = run_command(args, dir_, seconds(10));
    if (r.status != 0) {
      std::string cmd;
      for (const auto& a : args) cmd += a + " ";
      error_ = cmd + ": " + r.err;
      return false;
    }
    return true;
  }
  std::string ip_, dir_;
  std::vector<std::string> created_;
  bool ready_ = false;
  std::string error_;
};

class SeveralHosts : public IntegrationTest {
 protected:
  void SetUp() override {
    IntegrationTest::SetUp();
    const std::string ip = find_ip();
    if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root (running as uid " << ::geteuid() << ")";
    if (ip.empty()) GTEST_SKIP() << "network namespaces need iproute2's `ip`, not found";
    lab_ = std::make_unique<NetnsLab>(ip, dir_);
    if (!lab_->ready()) GTEST_SKIP() << "cannot create network namespaces: " << lab_->error();
    token_file_ = path("token");
    std::ofstream(token_file_) << kToken << "\n";
  }
  void TearDown() override {
    stop_all();  // processes first: they live in the namespaces
    lab_.reset();
    IntegrationTest::TearDown();
  }

  ServerProcess start_lab_server(const std::string& db, std::vector<std::string> extra = {}) {
    extra.insert(extra.end(), {"--token-file", token_file_});
    return start_server(db, kServerIp + ":0", extra, lab_->server);
  }

  std::unique_ptr<NetnsLab> lab_;
  std::string token_file_;
};

TEST_F(SeveralHosts, ServerAndClientsInThreeNamespacesFinishTheRun) {
  const std::string db = path("run.db");
  const std::int64_t run = create_sphere_run(db, 30, 5, 61);
  const ServerProcess server = start_lab_server(db);
  ASSERT_TRUE(server.process);
  ASSERT_EQ(server.address.substr(0, kServerIp.size() + 1), kServerIp + ":");
  start_client(server.address, "host-a", {"--token-file", token_file_}, lab_->a);
  start_client(server.address, "host-b", {"--token-file", token_file_}, lab_->b);
  ASSERT_TRUE(wait_for_state(db, run, store::RunState::done, seconds(60), {server.process}));
  expect_same_run(stored_history(db, run), reference_for(db, run));
  // Both came from their own host's address.
  const std::string log = server.process->output();
  EXPECT_NE(log.find("10.231.57.2:"), std::string::npos) << log;
  EXPECT_NE(log.find("10.231.57.3:"), std::string::npos) << log;
  // Without a token the server refuses to listen on this address.
  const auto refused = run_command({kServerBin, "--db", path("other.db"), "--listen", kServerIp + ":0"}, dir_,
                                   seconds(10), lab_->server);
  EXPECT_NE(refused.status, 0);
  EXPECT_NE(refused.err.find("refusing to listen on " + kServerIp + ":0 without a token"), std::string::npos)
      << refused.err;
}

TEST_F(SeveralHosts, LinkCutLongerThanTheLeaseLosesNothing) {
  const std::string db = path("run.db");
  const std::int64_t run = create_sphere_run(db, 30, 6, 62);
  // Leases of 1 s; the cut lasts 3 s.
  const ServerProcess server = start_lab_server(db, {"--lease-seconds", "1"});
  ASSERT_TRUE(server.process);
  ChildProcess* cut = start_client(server.address, "cut-off",
                                   {"--token-file", token_file_, "--eval-delay-ms", "40", "--response-timeout-ms",
                                    "2000"},
                                   lab_->a);
  start_client(server.address, "steady", {"--token-file", token_file_, "--eval-delay-ms", "10"}, lab_->b);
  const std::string cut_leases =
      "SELECT count(*) FROM leases JOIN clients ON clients.id = leases.client WHERE clients.name = 'cut-off' AND "
      "leases.state = 'outstanding'";
  auto outstanding = [&] {
    auto reader = open_reader(db);
    auto st = reader->db().prepare(cut_leases);
    auto row = st.value().step();
    return row.ok() && row.value() ? st.value().column_int64(0) : 0;
  };
  ASSERT_TRUE(wait_until(
      [&] {
        auto s = status(db, run);
        return s && s->evaluations >= 30 && outstanding() > 0;
      },
      seconds(30), {server.process, cut}));
  ASSERT_TRUE(lab_->set_link(lab_->a, "sa1", false)) << lab_->error();
  std::this_thread::sleep_for(seconds(3));
  ASSERT_TRUE(lab_->set_link(lab_->a, "sa1", true)) << lab_->error();
  ASSERT_TRUE(wait_for_state(db, run, store::RunState::done, seconds(60), {server.process}));
  expect_same_run(stored_history(db, run), reference_for(db, run));
  EXPECT_NE(server.process->output().find("lease(s) expired; their genomes are queued again"), std::string::npos)
      << server.process->output();
}

}  // namespace
}  // namespace strider::integration
