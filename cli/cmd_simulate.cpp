// strider simulate: one evaluation of a genome on a model, with the gait
// metrics; optionally the stick-figure kinematics as CSV.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/gait_json.hpp"
#include "cli/gait_text.hpp"
#include "cli/json_output.hpp"
#include "common/core/rng.hpp"
#include "common/genome/genome_file.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/gait_quality.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage =
    "usage: strider simulate --model FILE (--genome FILE | --random-genome SEED)\n"
    "                        [--json] [--kinematics FILE] [--dt SECONDS] [--no-early-stop]\n"
    "  --genome FILE         whitespace-separated genes, '#' comments\n"
    "  --random-genome SEED  every gene uniform within the model's bounds (seed: integer)\n"
    "  --json                one JSON object on stdout\n"
    "  --kinematics FILE     CSV of joint centres, contacts and trunk points every 10 ms\n"
    "  --dt SECONDS          override the model's time step (convergence studies)\n"
    "  --no-early-stop       simulate the whole time limit even after a fall\n";

constexpr CommandErrors kErrors{"simulate"};
int fail(const std::string& message, int status = 2) { return kErrors.fail(message, status); }

int run(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(
      args, {{"--model", "--genome", "--random-genome", "--kinematics", "--dt"},
             {"--json", "--help", "--no-early-stop"}});
  if (auto stop = check_usage(a, kUsage, {"--model"}, kErrors)) return *stop;
  if (a.has("--genome") == a.has("--random-genome"))
    return fail(std::string("give exactly one of --genome and --random-genome\n") + kUsage);

  sim::EvaluationOptions options;
  if (const auto dt = a.value("--dt")) {
    char* end = nullptr;
    options.dt_s = std::strtod(dt->c_str(), &end);
    if (dt->empty() || *end != '\0' || !(options.dt_s > 0) || options.dt_s > 0.1)
      return fail("--dt '" + *dt + "' is not a time step in (0, 0.1] s");
  }
  options.early_termination = !a.has("--no-early-stop");

  const auto model = load_model_file(*a.value("--model"));
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", to_string(model.errors()).c_str());
    return 1;
  }
  const genome::GenomeLayout layout(model.value());
  genome::Genome genes;
  std::string source;
  if (const auto path = a.value("--genome")) {
    auto g = genome::load_genome_file(*path);
    if (!g.ok()) {
      std::fprintf(stderr, "%s\n", to_string(g.errors()).c_str());
      return 1;
    }
    genes = g.value();
    source = *path;
  } else {
    const auto seed = parse_u64(*a.value("--random-genome"));
    if (!seed) return fail("--random-genome '" + *a.value("--random-genome") +
                           "' is not a seed (a non-negative integer below 2^64)");
    Rng rng(*seed);
    for (const auto& b : layout.all_bounds()) genes.push_back(rng.uniform(b.lo, b.hi));
    source = "<random genome " + std::to_string(*seed) + ">";
  }
  const auto kin_path = a.value("--kinematics");
  if (kin_path) options.kinematics_interval_s = 0.01;

  const auto result = sim::evaluate(model.value(), genes, options, source);
  if (!result.ok()) {
    std::fprintf(stderr, "%s\n", to_string(result.errors()).c_str());
    return 1;
  }
  const sim::EvaluationResult& r = result.value();
  if (kin_path) {
    std::ofstream out(*kin_path, std::ios::binary);
    out << sim::kinematics_csv(r.kinematics);
    out.close();
    if (!out) return fail("cannot write kinematics file '" + *kin_path + "'");
  }
  if (a.has("--json")) {
    Json j = gait_metrics_json(r);
    if (r.fell) j["fall_time"] = json_number(r.fall_time_s); else j["fall_time"] = nullptr;
    if (r.fell) j["fall_reason"] = r.fall_reason; else j["fall_reason"] = nullptr;
    j["steps"] = static_cast<long long>(r.steps);
    j["simulated_time_s"] = json_number(r.duration_s);
    j["diverged"] = r.diverged;
    if (r.diverged) j["diverged_reason"] = r.diverged_reason; else j["diverged_reason"] = nullptr;
    j["runs"] = static_cast<long long>(r.runs);
    j["start_speed_factor"] = json_number(r.start_speed_factor);
    if (const auto side = sim::cycle_time_bound_binding(model.value(), r.cycle_time_s))
      j["cycle_time_bound_binding"] = *side == sim::BoundSide::kLower ? "lower" : "upper";
    else
      j["cycle_time_bound_binding"] = nullptr;
    j["model_hash"] = model->content_hash;
    std::printf("%s\n", json_text(j).c_str());
    return 0;
  }
  std::printf("model           %s (%s)\n", model->name.c_str(), model->content_hash.substr(0, 12).c_str());
  std::printf("fitness         %.6g m\n", r.fitness);
  if (r.fell)
    std::printf("fell            yes, at t = %.4f s: %s\n", r.fall_time_s, r.fall_reason.c_str());
  else
    std::printf("fell            no\n");
  std::printf("distance        %.6g m in %.4g s (%zu steps)\n", r.distance_m, r.duration_s, r.steps);
  std::printf("speed           %.4g m/s over %zu whole cycles\n", r.speed_m_s, r.whole_cycles);
  if (r.diverged) std::printf("diverged        yes: %s (scored %.6g m, never rewarded)\n", r.diverged_reason.c_str(), r.fitness);
  if (r.runs > 1)
    std::printf("robust          worst of %zu start speeds: x%.4g\n", r.runs, r.start_speed_factor);
  if (const auto side = sim::cycle_time_bound_binding(model.value(), r.cycle_time_s))
    std::printf("cycle time      %.4g s, on the %s (binding)\n", r.cycle_time_s,
                sim::describe_binding(model.value(), *side).c_str());
  else
    std::printf("cycle time      %.4g s\n", r.cycle_time_s);
  print_stride_lines(r, 16);
  std::printf("metabolic       %.6g J\n", r.metabolic_energy_j);
  std::printf("mechanical      %.6g J\n", r.mechanical_energy_j);
  return 0;
}

const bool kRegistered = register_command(
    {"simulate", "simulate one genome on a model and print fitness and gait metrics", &run});

}  // namespace
}  // namespace strider::cli
