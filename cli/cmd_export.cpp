// strider export: a run's best genome as a genome file that
// `strider simulate --genome` reads (genes printed exactly, "#" header).
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/gait_check.hpp"
#include "cli/service_db.hpp"

namespace strider::cli {
namespace {

constexpr const char* kUsage =
    "usage: strider export --db FILE --run RUN -o FILE [--model-out FILE]\n"
    "  writes the run's best recorded genome (verified or not; the header says which)\n"
    "  for `strider simulate --model MODEL --genome FILE`, and reports its re-simulation\n"
    "  at half the run's time step\n"
    "  --model-out FILE  also write the run's model (with the run's settings: step, robust\n"
    "                    start speeds), the model that reproduces the fitness exactly\n";

constexpr CommandErrors kErrors{"export"};
int fail(const std::string& message, int status = 2) { return kErrors.fail(message, status); }

int run(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(args, {{"--db", "--run", "-o", "--model-out"}, {"--help"}});
  if (auto stop = check_usage(a, kUsage, {"--db", "--run", "-o"}, kErrors)) return *stop;
  const auto id = service::parse_run_id(*a.value("--run"));
  if (!id) return fail("--run '" + *a.value("--run") + "' is not a run id (a positive integer)");
  auto reader = service::open_reader(*a.value("--db"));
  if (!reader.ok()) return kErrors.fail_diagnostics(reader.errors());
  auto best = reader.value()->best_genome(*id);
  if (!best.ok()) return kErrors.fail_diagnostics(best.errors());
  if (!best.value()) return fail("run " + std::to_string(*id) + " has no evaluated genome yet", 1);
  const std::string path = *a.value("-o");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << service::export_genome_text(*best.value());
    out.close();
    if (!out) return fail("cannot write '" + path + "'", 1);
  }
  const store::GenomeRecord& g = *best.value();
  std::printf("run %lld generation %d individual %d: fitness %s (%s), %zu genes -> %s\n", static_cast<long long>(g.run),
              g.generation, g.index, service::fmt(g.fitness, 17).c_str(), g.status.c_str(), g.genes.size(),
              path.c_str());
  auto run_row = service::find_run(*reader.value(), *id);
  if (!run_row.ok()) return kErrors.fail_diagnostics(run_row.errors());
  if (const auto& hash = run_row.value().model_hash) {
    if (const auto check = check_gait(*reader.value(), *hash, g.genes)) std::fputs(describe(*check).c_str(), stdout);
    if (const auto model_out = a.value("--model-out")) {
      const auto xml = reader.value()->model_xml(*hash);
      if (!xml.ok() || !xml.value()) return fail("run " + std::to_string(*id) + "'s model " + *hash + " is not in the database", 1);
      std::ofstream out(*model_out, std::ios::binary | std::ios::trunc);
      out << *xml.value();
      out.close();
      if (!out) return fail("cannot write '" + *model_out + "'", 1);
      std::printf("model %s -> %s\n", hash->c_str(), model_out->c_str());
    }
  } else if (a.has("--model-out")) {
    return fail("run " + std::to_string(*id) + " optimises a synthetic objective: it has no model to write", 1);
  }
  return 0;
}

const bool kRegistered =
    register_command({"export", "write a run's best genome to a file `strider simulate --genome` loads", &run});

}  // namespace
}  // namespace strider::cli
