// strider morph: gait morphing's step. Writes the model with its start
// state taken from a gait at the end of its last whole cycle; the next run
// (strider run create --model OUT --from GENOME) starts there.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/json_output.hpp"
#include "common/genome/genome_file.hpp"
#include "common/model/model_loader.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/gait_morph.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage =
    "usage: strider morph --model FILE --genome FILE -o FILE [--json]\n"
    "  --model FILE   the model the gait ran on\n"
    "  --genome FILE  the gait (whitespace-separated genes, '#' comments)\n"
    "  -o FILE        the morphed model: the same file with <start_state> set to the\n"
    "                 gait's state at the end of its last whole cycle\n"
    "  --json         one JSON object on stdout\n";

constexpr CommandErrors kErrors{"morph"};
int fail(const std::string& message, int status = 2) { return kErrors.fail(message, status); }

int run(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--model", "--genome", "-o"}, {"--json", "--help"}});
  if (auto stop = check_usage(a, kUsage, {"--model", "--genome", "-o"}, kErrors)) return *stop;

  const auto model = load_model_file(*a.value("--model"));
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", to_string(model.errors()).c_str());
    return 1;
  }
  const std::string genome_path = *a.value("--genome");
  const auto genes = genome::load_genome_file(genome_path);
  if (!genes.ok()) {
    std::fprintf(stderr, "%s\n", to_string(genes.errors()).c_str());
    return 1;
  }
  const auto morphed = sim::morph_model(model.value(), genes.value(), genome_path);
  if (!morphed.ok()) {
    std::fprintf(stderr, "%s\n", to_string(morphed.errors()).c_str());
    return 1;
  }
  const sim::MorphedModel& m = morphed.value();
  const std::string out_path = *a.value("-o");
  std::ofstream out(out_path, std::ios::binary | std::ios::trunc);
  out << m.model.text;
  out.close();
  if (!out) return fail("cannot write model file '" + out_path + "'");

  // The gait re-run from its new start, for the user to compare.
  sim::EvaluationOptions options;
  options.start_speed_factors = {1.0};
  options.step_factors = {1.0};
  const auto again = sim::evaluate(m.model, genes.value(), options, genome_path);
  if (!again.ok()) {
    std::fprintf(stderr, "%s\n", to_string(again.errors()).c_str());
    return 1;
  }
  const sim::EvaluationResult& r = again.value();
  if (a.has("--json")) {
    Json j = Json::object();
    j["model_hash"] = m.model.content_hash;
    j["cycle"] = static_cast<long long>(m.cycle);
    j["time_s"] = json_number(m.time_s);
    j["phase"] = json_number(m.model.start_state->phase);
    j["skipped"] = m.skipped;
    j["gait_distance_m"] = json_number(m.distance_m);
    j["from_new_start_distance_m"] = json_number(r.distance_m);
    j["from_new_start_fell"] = r.fell;
    std::printf("%s\n", json_text(j).c_str());
    return 0;
  }
  std::printf("morphed model   %s (%s)\n", out_path.c_str(), m.model.content_hash.substr(0, 12).c_str());
  std::printf("start state     end of whole cycle %zu, t = %.4f s, phase %.4g\n", m.cycle, m.time_s,
              m.model.start_state->phase);
  if (!m.skipped.empty()) std::printf("                (%s)\n", m.skipped.c_str());
  std::printf("gait            %.6g m from the model's start\n", m.distance_m);
  std::printf("from new start  %.6g m, %s\n", r.distance_m,
              r.fell ? ("falls at t = " + std::to_string(r.fall_time_s) + " s").c_str() : "stays up");
  return 0;
}

const bool kRegistered = register_command(
    {"morph", "write a model whose start state is a gait's state at the end of a whole cycle", &run});

}  // namespace
}  // namespace strider::cli
