// strider-bench-isolation: evaluations per second of one fixed genome on
// one thread, (a) in-process (evaluate_lease_item), (b) a forked child per
// item (the 2d3d1d2 scheme: fork, evaluate, write the result, exit, wait),
// (c) the client's persistent child (IsolatedEvaluator). The three are
// interleaved in rounds, so a shared machine's load falls on all alike;
// all results are checked bit-identical. Prints "name: value" lines.
//
// usage: strider-bench-isolation [MODEL [DT_S [EVALUATIONS]]]
//        (defaults: models/homo.xml, 0.001, 200)
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "client/isolated_evaluation.hpp"
#include "client/item_evaluator.hpp"
#include "client/model_cache.hpp"
#include "common/core/denormals.hpp"
#include "common/core/rng.hpp"
#include "common/core/sha256.hpp"
#include "common/flags/flag_parser.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/sim/ode_runtime.hpp"

namespace {

using strider::client::CachedModel;
using strider::protocol::LeaseItem;
using strider::protocol::ResultItem;

// (b): the fork-per-item loop of 2d3d1d2, reduced to its system calls.
ResultItem fork_per_item(const CachedModel& model, const LeaseItem& item) {
  int fds[2];
  if (::pipe(fds) != 0) std::abort();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const ResultItem r = strider::client::evaluate_lease_item(model, item);
    const double numbers[8] = {static_cast<double>(r.status), r.fitness, r.fall_time_s, r.speed_m_s,
                               r.cycle_time_s, r.stride_length_m, r.metabolic_energy_j, r.mechanical_energy_j};
    (void)!::write(fds[1], numbers, sizeof numbers);
    ::_exit(0);
  }
  ::close(fds[1]);
  double numbers[8] = {};
  std::size_t got = 0;
  while (got < sizeof numbers) {
    const ssize_t n = ::read(fds[0], reinterpret_cast<char*>(numbers) + got, sizeof numbers - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ResultItem r;
  r.individual_id = item.individual_id;
  r.status = static_cast<strider::protocol::EvaluationStatus>(static_cast<int>(numbers[0]));
  r.fitness = numbers[1];
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kUsage =
      "usage: strider-bench-isolation [MODEL [DT_S [EVALUATIONS]]]  (defaults: models/homo.xml, 0.001, 200)\n";
  const auto parsed = strider::flags::positional_arguments(argc, argv, "strider-bench-isolation", kUsage, 3);
  if (const int* status = std::get_if<int>(&parsed)) return *status;
  const auto& given = std::get<std::vector<std::string>>(parsed);
  const std::string path = given.size() > 0 ? given[0] : STRIDER_MODELS_DIR "/homo.xml";
  const std::string dt = given.size() > 1 ? given[1] : "0.001";
  const int evaluations = given.size() > 2 ? std::atoi(given[2].c_str()) : 200;
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto at = text.find("dt_s=\"");
  if (at == std::string::npos) {
    std::fprintf(stderr, "%s: no dt_s\n", path.c_str());
    return 1;
  }
  text.replace(at + 6, text.find('"', at + 6) - (at + 6), dt);
  strider::client::ModelCache cache;
  auto added = cache.add(strider::sha256_hex(text), text);
  if (!added.ok()) {
    std::fprintf(stderr, "%s\n", strider::to_string(added.errors()).c_str());
    return 1;
  }
  const CachedModel& model = *added.value();
  strider::sim::prepare_ode_for_this_thread();
  strider::flush_denormals_on_this_thread();
  strider::Rng rng(20261218);
  LeaseItem item{1, {}};
  const strider::genome::GenomeLayout layout(*model.model);
  for (const auto& b : layout.all_bounds()) item.genome.push_back(rng.uniform(b.lo, b.hi));

  strider::client::IsolatedEvaluator persistent;
  using Clock = std::chrono::steady_clock;
  Clock::duration t_in{}, t_fork{}, t_child{};
  int mismatches = 0;
  const ResultItem reference = strider::client::evaluate_lease_item(model, item);
  constexpr int kPerRound = 10;
  const int rounds = (evaluations + kPerRound - 1) / kPerRound;
  for (int round = 0; round < rounds; ++round) {
    auto t0 = Clock::now();
    for (int i = 0; i < kPerRound; ++i) mismatches += !(strider::client::evaluate_lease_item(model, item) == reference);
    auto t1 = Clock::now();
    for (int i = 0; i < kPerRound; ++i) {
      const ResultItem r = fork_per_item(model, item);
      mismatches += std::memcmp(&r.fitness, &reference.fitness, sizeof(double)) != 0 || r.status != reference.status;
    }
    auto t2 = Clock::now();
    for (int i = 0; i < kPerRound; ++i) mismatches += !(persistent.evaluate(model, item) == reference);
    auto t3 = Clock::now();
    t_in += t1 - t0;
    t_fork += t2 - t1;
    t_child += t3 - t2;
  }
  const double n = rounds * kPerRound;
  const auto secs = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  std::printf("model: %s\n", path.c_str());
  std::printf("dt_s: %s\n", dt.c_str());
  std::printf("steps_per_evaluation: %.0f\n", model.model->world.time_limit_s / std::stod(dt));
  std::printf("evaluations_each: %.0f\n", n);
  std::printf("in_process_evals_per_s: %.2f\n", n / secs(t_in));
  std::printf("fork_per_item_evals_per_s: %.2f\n", n / secs(t_fork));
  std::printf("persistent_child_evals_per_s: %.2f\n", n / secs(t_child));
  std::printf("fork_per_item_overhead_ms: %.3f\n", 1e3 * (secs(t_fork) - secs(t_in)) / n);
  std::printf("persistent_child_overhead_ms: %.3f\n", 1e3 * (secs(t_child) - secs(t_in)) / n);
  std::printf("persistent_children_started: %zu\n", persistent.children_started());
  std::printf("mismatches: %d\n", mismatches);
  return mismatches == 0 ? 0 : 2;
}
