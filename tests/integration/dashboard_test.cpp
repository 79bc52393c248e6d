// The dashboard in a real browser: strider-server --http with a token and
// two clients finishing a small run of the test biped on loopback; then
// headless Chromium (Debian's chromium) loads the page and its DOM must show
// the run, a progress curve with points and the gait canvas with frames.
// Raw requests check the token (401) and that malformed or oversized
// requests get 400 while the server keeps serving. Skipped, saying why,
// where Chromium is missing or cannot start.
//
// STRIDER_DASHBOARD_SCREENSHOT=FILE also copies the screenshot there
// (docs/dashboard.png is made this way).
#include <cstdlib>
#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "tests/http/raw_http.hpp"
#include "tests/integration/integration_fixture.hpp"

namespace strider::integration {
namespace {

using server::http::testing::round_trip;
using server::http::testing::get_request;

const std::string kToken = "dashboard-test-token-0123456789";

// The first of Debian's and other distributions' names found on PATH.
std::string find_chromium() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"}) {
    std::size_t at = 0;
    while (at <= dirs.size()) {
      const auto colon = dirs.find(':', at);
      const std::string dir = dirs.substr(at, colon == std::string::npos ? std::string::npos : colon - at);
      const std::string candidate = dir + "/" + name;
      if (!dir.empty() && ::access(candidate.c_str(), X_OK) == 0) return candidate;
      if (colon == std::string::npos) break;
      at = colon + 1;
    }
  }
  return "";
}

std::string body_of(const std::string& response) {
  const auto at = response.find("\r\n\r\n");
  return at == std::string::npos ? "" : response.substr(at + 4);
}

bool status_is(const std::string& response, int status) {
  return response.rfind("HTTP/1.1 " + std::to_string(status) + " ", 0) == 0;
}

class Dashboard : public IntegrationTest {
 protected:
  std::string bearer() const { return "Authorization: Bearer " + kToken + "\r\n"; }

  // Headless Chromium on `url`; extra flags decide what it produces.
  ProcessResult chromium(const std::vector<std::string>& flags, const std::string& url) {
    std::vector<std::string> argv = {chromium_,
                                     "--headless",
                                     "--no-sandbox",  // as root in a container; the page is our own
                                     "--disable-gpu",
                                     "--no-first-run",
                                     "--disable-extensions",
                                     // A fresh profile each time: one still held by an
                                     // exiting browser would hand the page to it.
                                     "--user-data-dir=" + path("chromium-profile-" + std::to_string(++runs_)),
                                     "--window-size=1440,900",
                                     "--hide-scrollbars"};
    argv.insert(argv.end(), flags.begin(), flags.end());
    argv.push_back(url);
    return run_command(argv, dir_, seconds(90));
  }

  std::string chromium_;
  int runs_ = 0;
};

TEST_F(Dashboard, BrowserShowsRunCurveAndGaitAndTheServerRefusesBadRequests) {
  chromium_ = find_chromium();
  if (chromium_.empty()) GTEST_SKIP() << "no chromium on PATH (Debian: apt-get install chromium; scripts/install-deps.sh)";
  if (const auto probe = chromium({"--dump-dom"}, "about:blank"); probe.status != 0)
    GTEST_SKIP() << chromium_ << " cannot run here (status " << probe.status << "): " << tail(probe.err, 800);

  const std::string db = path("run.db");
  const std::string token_file = path("token");
  {
    std::ofstream(token_file) << kToken << "\n";
  }
  const std::int64_t run = create_run(db, {"--model", kModelsDir + "/test-biped.xml", "--name", "dashboard-biped",
                                           "--population", "8", "--generations", "3", "--seed", "5",
                                           "--stall-generations", "0"});
  ASSERT_GT(run, 0);
  const ServerProcess server = start_server(db, "127.0.0.1:0", {"--token-file", token_file, "--http", "127.0.0.1:0"});
  ASSERT_TRUE(server.process);
  std::string dashboard;
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string out = server.process->output();
        const auto at = out.find("dashboard on http://");
        const auto eol = at == std::string::npos ? at : out.find('\n', at);
        if (eol == std::string::npos) return false;
        // "dashboard on http://ADDR:PORT/" -> "ADDR:PORT"
        constexpr std::size_t kPrefix = sizeof("dashboard on http://") - 1;
        dashboard = out.substr(at + kPrefix, eol - at - kPrefix);
        if (!dashboard.empty() && dashboard.back() == '/') dashboard.pop_back();
        return true;
      },
      seconds(10), {server.process}))
      << server.process->output();
  const auto port = static_cast<unsigned short>(std::stoi(dashboard.substr(dashboard.rfind(':') + 1)));

  for (const char* id : {"alpha", "beta"}) start_client(server.address, id, {"--token-file", token_file});
  ASSERT_TRUE(wait_for_state(db, run, store::RunState::done, seconds(120), {server.process}));

  // The token: without it (or with a wrong one) the API says 401; with it, the run.
  EXPECT_TRUE(status_is(round_trip(port, get_request("/api/runs")), 401));
  EXPECT_TRUE(status_is(round_trip(port, get_request("/api/runs", "Authorization: Bearer not-the-token\r\n")), 401));
  const std::string runs = round_trip(port, get_request("/api/runs", bearer()));
  EXPECT_TRUE(status_is(runs, 200)) << runs;
  EXPECT_NE(body_of(runs).find("\"name\":\"dashboard-biped\""), std::string::npos) << runs;
  EXPECT_NE(body_of(runs).find("\"state\":\"done\""), std::string::npos) << runs;
  // The clients that did the work, with their results (published once per
  // stats tick, which a fast run may finish before).
  std::string clients;
  wait_until(
      [&] {
        clients = body_of(round_trip(port, get_request("/api/clients", bearer())));
        return clients.find("\"name\":\"beta\"") != std::string::npos;
      },
      seconds(15), {server.process});
  EXPECT_NE(clients.find("\"name\":\"alpha\""), std::string::npos) << clients;
  EXPECT_NE(clients.find("\"name\":\"beta\""), std::string::npos) << clients;

  // Malformed and oversized requests: 400, and the server goes on.
  EXPECT_TRUE(status_is(round_trip(port, "\x16\x03\x01 not http at all\r\n\r\n"), 400));
  EXPECT_TRUE(status_is(round_trip(port, get_request("/", "X-Junk: " + std::string(64 * 1024, 'x') + "\r\n")), 400));
  EXPECT_TRUE(status_is(round_trip(port, "GET /api/runs HTTP/1.1\r\nHost: x\r\nContent-Length: 1000000\r\n\r\n" +
                                           std::string(20000, 'y')),
                        400));
  EXPECT_TRUE(status_is(round_trip(port, get_request("/")), 200));
  EXPECT_TRUE(server.process->running());

  // Warm the gait cache (one simulation) so the browser gets it at once.
  std::string gait;
  ASSERT_TRUE(wait_until(
      [&] {
        gait = round_trip(port, get_request("/api/runs/" + std::to_string(run) + "/gait", bearer()));
        if (status_is(gait, 200)) return true;
        std::this_thread::sleep_for(milliseconds(200));
        return false;
      },
      seconds(60), {server.process}))
      << gait;
  EXPECT_NE(gait.find("\"frames\":[["), std::string::npos);

  // The page without the token: the login form.
  const std::string url = "http://" + dashboard;
  const auto locked = chromium({"--dump-dom", "--virtual-time-budget=3000"}, url);
  ASSERT_EQ(locked.status, 0) << locked.err;
  EXPECT_NE(locked.out.find("id=\"login-form\""), std::string::npos) << tail(locked.err, 2000);
  EXPECT_NE(locked.out.find("<section id=\"login\" class=\"login\">"), std::string::npos)
      << "the login section should be shown:\n" << locked.out;
  EXPECT_EQ(locked.out.find("dashboard-biped"), std::string::npos) << "run data without the token";

  // With the token (in the fragment: never sent to the server, never logged).
  const auto dom = chromium({"--dump-dom", "--virtual-time-budget=6000"}, url + "#token=" + kToken);
  ASSERT_EQ(dom.status, 0) << dom.err;
  const std::string& html = dom.out;
  EXPECT_NE(html.find("<td class=\"name\">dashboard-biped</td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<span class=\"badge done\">done</span>"), std::string::npos) << html;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(html, m, std::regex("<polyline id=\"curve-best\"[^>]*data-points=\"(\\d+)\"")))
      << "no best-fitness curve:\n" << html;
  EXPECT_EQ(std::stoi(m[1]), 3) << "one point per completed generation";
  EXPECT_TRUE(std::regex_search(html, std::regex("<polyline id=\"curve-best\"[^>]*points=\"[0-9.]+,[0-9.]+ ")));
  ASSERT_TRUE(std::regex_search(html, m, std::regex("<canvas id=\"gait-canvas\"[^>]*data-frames=\"(\\d+)\"")))
      << "no gait canvas with frames:\n" << html;
  // Every frame the API served for the best run (one per frame_interval_s
  // until the run ends), and more than a still picture.
  const auto served = nlohmann::json::parse(body_of(gait))["gait"]["frames"].size();
  EXPECT_GT(served, 5u);
  EXPECT_EQ(static_cast<std::size_t>(std::stoi(m[1])), served);
  EXPECT_NE(html.find("<td>alpha</td>"), std::string::npos) << "clients table";

  // A screenshot to look at.
  const std::string png = path("dashboard.png");
  const auto shot = chromium({"--screenshot=" + png, "--virtual-time-budget=6000"}, url + "#token=" + kToken);
  ASSERT_EQ(shot.status, 0) << shot.err;
  const std::string image = read_file(png);
  ASSERT_GT(image.size(), 10000u);
  EXPECT_EQ(image.substr(1, 3), "PNG");
  if (const char* keep = std::getenv("STRIDER_DASHBOARD_SCREENSHOT"))
    std::filesystem::copy_file(png, keep, std::filesystem::copy_options::overwrite_existing);
}

}  // namespace
}  // namespace strider::integration
