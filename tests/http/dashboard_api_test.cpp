// The JSON API on a real database: a synthetic-objective run with two
// completed generations, live figures from a LiveBoard, and the errors a
// browser may meet (unknown ids and paths, a run with no body to draw).
#include "server/http/dashboard_api.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/objective/synthetic_objective.hpp"
#include "server/opt/genetic_algorithm.hpp"
#include "server/store/store.hpp"
#include "tests/store/temp_dir.hpp"

namespace strider::server::http {
namespace {

using nlohmann::json;

class DashboardApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto s = store::Store::open(dir_.file("d.db"));
    ASSERT_TRUE(s.ok()) << to_string(s.errors());
    store_ = std::move(s).value();
    opt::GaParams p;
    p.population_size = 6;
    p.max_generations = 5;
    p.elite_count = 1;
    p.stall_generations = 0;
    auto ga = opt::GeneticAlgorithm::create(p, opt::synthetic_genome_bounds(), 3);
    ASSERT_TRUE(ga.ok());
    opt::GeneticAlgorithm o = std::move(ga).value();
    store::RunInfo info;
    info.name = "sphere \xff run";  // not UTF-8: must not break the JSON
    info.objective = "sphere";
    info.seed = 3;
    info.ga_params = p.to_text();
    auto id = store_->create_run(info, o).get();
    ASSERT_TRUE(id.ok()) << to_string(id.errors());
    run_ = id.value();
    const auto f = opt::SyntheticObjective::by_name("sphere").value();
    for (int g = 0; g < 2; ++g) {
      for (int i : o.pending()) {
        const double fit = f.fitness(o.ask()[static_cast<std::size_t>(i)].genes);
        ASSERT_TRUE(store_->record_result({run_, o.generation(), i, fit, {}, {}}).get().ok());
        ASSERT_TRUE(o.tell(i, fit).ok());
        ++evaluated_;
      }
      const auto summary = o.summary().value();
      best_[g] = summary.best_fitness;
      ASSERT_TRUE(o.advance().ok());
      ASSERT_TRUE(store_->advance_generation(run_, summary, o).get().ok());
    }
    board_ = std::make_shared<LiveBoard>();
    LiveSnapshot live;
    live.listen = "127.0.0.1:7000";
    live.clients.push_back({7, "alpha", "127.0.0.1:5000", 1, 40, 12.5});
    live.runs.push_back({run_, 12.5, 1, 2, 0});
    board_->publish(live);
    auto api = DashboardApi::open(dir_.file("d.db"), board_);
    ASSERT_TRUE(api.ok()) << to_string(api.errors());
    api_ = std::move(api).value();
  }

  json get(const std::string& path, int status = 200) {
    const HttpResponse r = api_->get(path);
    EXPECT_EQ(r.status, status) << path << ": " << r.body;
    return json::parse(r.body);
  }

  store::testing::TempDir dir_;
  std::unique_ptr<store::Store> store_;
  std::shared_ptr<LiveBoard> board_;
  std::unique_ptr<DashboardApi> api_;
  std::int64_t run_ = 0;
  double best_[2] = {0, 0};
  std::int64_t evaluated_ = 0;
};

TEST_F(DashboardApiTest, RunsWithStateProgressAndLiveFigures) {
  const json runs = get("/runs");
  ASSERT_EQ(runs.size(), 1u);
  const json& r = runs[0];
  EXPECT_EQ(r["id"], run_);
  EXPECT_EQ(r["state"], "running");
  EXPECT_EQ(r["species"], "sphere");
  EXPECT_EQ(r["generation"], 2);
  EXPECT_EQ(r["max_generations"], 5);
  EXPECT_EQ(r["evaluations"], evaluated_);
  EXPECT_EQ(r["population"], 6);
  EXPECT_EQ(r["has_body"], false);
  EXPECT_DOUBLE_EQ(r["evaluations_per_s"].get<double>(), 12.5);
  EXPECT_EQ(r["leases_outstanding"], 2);
  EXPECT_TRUE(r["campaign"].is_null());
}

TEST_F(DashboardApiTest, GenerationCurve) {
  const json g = get("/runs/" + std::to_string(run_) + "/generations");
  ASSERT_EQ(g["generations"].size(), 2u);
  EXPECT_EQ(g["generations"][0]["generation"], 0);
  EXPECT_DOUBLE_EQ(g["generations"][0]["best_fitness"].get<double>(), best_[0]);
  EXPECT_DOUBLE_EQ(g["generations"][1]["best_fitness"].get<double>(), best_[1]);
  EXPECT_TRUE(g["generations"][1]["mean_fitness"].is_number());
  EXPECT_LE(g["generations"][1]["mean_fitness"].get<double>(), best_[1]);
}

TEST_F(DashboardApiTest, ClientsAndOverview) {
  const json c = get("/clients");
  ASSERT_EQ(c["clients"].size(), 1u);
  EXPECT_EQ(c["clients"][0]["name"], "alpha");
  EXPECT_DOUBLE_EQ(c["clients"][0]["evaluations_per_s"].get<double>(), 12.5);
  EXPECT_EQ(c["clients_connected"], 1);
  const json o = get("/overview");
  EXPECT_EQ(o["runs"].size(), 1u);
  EXPECT_TRUE(o["campaigns"].is_array());
  EXPECT_EQ(o["server"]["listen"], "127.0.0.1:7000");
  EXPECT_EQ(o["clients"]["clients"].size(), 1u);
}

TEST_F(DashboardApiTest, ErrorsAreJsonWithTheRightStatus) {
  EXPECT_NE(get("/runs/" + std::to_string(run_) + "/gait", 404)["error"].get<std::string>().find("no body"),
            std::string::npos);
  get("/runs/999/generations", 404);
  get("/runs/999/gait", 404);
  get("/runs/-1/generations", 404);
  get("/runs/1x/generations", 404);
  get("/runs/99999999999999999999999/generations", 404);
  get("/campaigns/4", 404);
  get("/campaigns/4/rounds/0/gait", 404);
  get("/nothing", 404);
  get("", 404);
}

TEST_F(DashboardApiTest, WithoutACoordinatorLiveFiguresAreZero) {
  auto api = DashboardApi::open(dir_.file("d.db"), nullptr);
  ASSERT_TRUE(api.ok());
  const json runs = json::parse(api.value()->get("/runs").body);
  EXPECT_EQ(runs[0]["evaluations_per_s"], 0.0);
  const json c = json::parse(api.value()->get("/clients").body);
  EXPECT_TRUE(c["clients"].empty());
}

}  // namespace
}  // namespace strider::server::http
