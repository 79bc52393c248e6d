// Scale benchmark for the store (prints figures, asserts nothing timed).
// Usage: bench_store_scale [individuals=1000000] [dir=/tmp]
// Fills a fresh database with `individuals` rows (61-gene genomes, 1000 per
// generation, spread over 8 species x 10 runs, 0.1% verified) using multi-row
// prepared inserts in large transactions, then times the status and
// best-verified-per-species queries and prints their query plans.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "common/core/rng.hpp"
#include "common/flags/flag_parser.hpp"
#include "server/store/genome_blob.hpp"
#include "server/store/store.hpp"

using namespace strider;
using namespace strider::store;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void plan(SqliteDb& db, const std::string& sql) {
  auto st = db.prepare("EXPLAIN QUERY PLAN " + sql);
  if (!st.ok()) {
    std::printf("  cannot explain: %s\n", to_string(st.errors()).c_str());
    return;
  }
  std::printf("  %s\n", sql.c_str());
  while (st.value().step().value()) std::printf("    %s\n", st.value().column_text(3).c_str());
}

void check(const Status& s) {
  if (!s.ok()) {
    std::fprintf(stderr, "%s", to_string(s.errors()).c_str());
    std::exit(1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  constexpr const char* kUsage = "usage: bench_store_scale [individuals=1000000] [dir=/tmp]\n";
  const auto parsed = flags::positional_arguments(argc, argv, "bench_store_scale", kUsage, 2);
  if (const int* status = std::get_if<int>(&parsed)) return *status;
  const auto& given = std::get<std::vector<std::string>>(parsed);
  const std::int64_t n = given.size() > 0 ? std::atoll(given[0].c_str()) : 1000000;
  const std::string dir_root = given.size() > 1 ? given[1] : "/tmp";
  const auto dir = std::filesystem::path(dir_root) / ("strider-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bench.db").string();
  constexpr int kSpecies = 8, kRunsPerSpecies = 10, kPopulation = 1000, kGenes = 61, kRowsPerInsert = 100;
  const int runs = kSpecies * kRunsPerSpecies;
  const std::int64_t per_run = (n + runs - 1) / runs;

  { auto store = Store::open(path); if (!store.ok()) { std::fprintf(stderr, "%s", to_string(store.errors()).c_str()); return 1; } }
  auto opened = SqliteDb::open(path, false, Durability::normal, false);
  SqliteDb& db = opened.value();
  // Bulk fill only: the real server keeps synchronous=FULL.
  check(db.exec("PRAGMA synchronous = OFF; PRAGMA cache_size = -262144"));
  const auto t_fill = Clock::now();
  check(db.exec("BEGIN"));
  for (int s = 0; s < kSpecies; ++s) {
    auto st = db.prepare("INSERT INTO models (hash, name, xml, created_ms) VALUES (?, ?, '<model/>', 0)");
    st.value().bind(1, "hash" + std::to_string(s)).bind(2, "species " + std::to_string(s));
    check(st.value().run());
    for (int r = 0; r < kRunsPerSpecies; ++r) {
      auto rs = db.prepare(
          "INSERT INTO runs (name, model_hash, state, seed, ga_params, optimiser_kind, created_ms, "
          "updated_ms) VALUES ('bench', ?, 'running', 1, '', 'ga', 0, 0)");
      rs.value().bind(1, "hash" + std::to_string(s));
      check(rs.value().run());
    }
  }
  std::string sql = "INSERT INTO individuals (run, generation, idx, genome, status, fitness, distance_m, evaluated_ms) VALUES ";
  for (int i = 0; i < kRowsPerInsert; ++i) sql += i ? ",(?,?,?,?,?,?,?,0)" : "(?,?,?,?,?,?,?,0)";
  auto insert = db.prepare(sql);
  Rng rng(1);
  std::vector<double> genes(kGenes);
  std::int64_t written = 0, in_txn = 0;
  int bound = 0;
  for (int run = 1; run <= runs && written < n; ++run) {
    for (std::int64_t k = 0; k < per_run && written < n; ++k, ++written) {
      for (double& g : genes) g = rng.uniform01();
      const double fitness = 30.0 * rng.uniform01();
      const bool verified = rng.below(1000) == 0;
      const int base = bound * 7;
      insert.value().bind(base + 1, run).bind(base + 2, static_cast<std::int64_t>(k / kPopulation));
      insert.value().bind(base + 3, static_cast<std::int64_t>(k % kPopulation)).bind_blob(base + 4, encode_genome(genes));
      insert.value().bind(base + 5, std::string_view(verified ? "verified" : "done")).bind(base + 6, fitness);
      insert.value().bind(base + 7, fitness);
      if (++bound == kRowsPerInsert) {
        check(insert.value().run());
        bound = 0;
        if ((in_txn += kRowsPerInsert) >= 500000) {
          check(db.exec("COMMIT; BEGIN"));
          in_txn = 0;
        }
      }
    }
  }
  check(db.exec("COMMIT"));
  if (bound) std::printf("note: last %d rows (less than one multi-row insert) not written\n", bound);
  const double fill_s = seconds_since(t_fill);
  // Counters and generation rows as the server would have kept them.
  const auto t_fix = Clock::now();
  check(db.exec(
      "UPDATE runs SET evaluations = (SELECT count(*) FROM individuals WHERE run = runs.id), "
      "generation = (SELECT max(generation) FROM individuals WHERE run = runs.id);"
      "INSERT INTO generations (run, idx, best_fitness, mean_fitness, started_ms, completed_ms) "
      "SELECT run, generation, max(fitness), avg(fitness), 0, 0 FROM individuals GROUP BY run, generation;"
      "ANALYZE;"));
  const double fix_s = seconds_since(t_fix);
  std::printf("filled %lld individuals in %.1f s (%.0f rows/s); counters+ANALYZE %.1f s; file %.2f GB\n",
              static_cast<long long>(written), fill_s, static_cast<double>(written) / fill_s, fix_s,
              static_cast<double>(std::filesystem::file_size(path)) / 1e9);

  auto store = Store::open(path);
  if (!store.ok()) return 1;
  auto reader = store.value()->reader().value();
  std::printf("query plans:\n");
  plan(reader->db(), "SELECT name, state, generation, evaluations, best_fitness FROM runs WHERE id = 5");
  plan(reader->db(),
       "SELECT best_fitness, mean_fitness FROM generations WHERE run = 5 AND completed_ms IS NOT NULL ORDER BY idx DESC LIMIT 1");
  plan(reader->db(), "SELECT count(*), count(fitness) FROM individuals WHERE run = 5 AND generation = 3");
  plan(reader->db(), "SELECT count(*) FROM leases WHERE run = 5 AND state = 'outstanding'");
  plan(reader->db(),
       "SELECT r.id, b.fitness FROM runs r LEFT JOIN models m ON m.hash = r.model_hash JOIN individuals b ON b.id = "
       "(SELECT i.id FROM individuals i WHERE i.run = r.id AND i.status = 'verified' ORDER BY i.fitness DESC LIMIT 1) "
       "ORDER BY r.id");

  const int status_calls = 2000;
  auto t = Clock::now();
  for (int i = 0; i < status_calls; ++i) {
    auto s = reader->run_status(1 + i % runs);
    if (!s.ok()) return 1;
  }
  const double status_us = seconds_since(t) / status_calls * 1e6;
  const int best_calls = 200;
  t = Clock::now();
  std::size_t species = 0;
  for (int i = 0; i < best_calls; ++i) species = reader->best_verified_per_species().value().size();
  const double best_us = seconds_since(t) / best_calls * 1e6;
  t = Clock::now();
  for (int i = 0; i < status_calls; ++i) (void)reader->best_genome(1 + i % runs);
  const double export_us = seconds_since(t) / status_calls * 1e6;
  std::printf("run_status: %.1f us/call; best_verified_per_species (%zu species, %d runs): %.1f us/call; "
              "best_genome: %.1f us/call\n",
              status_us, species, runs, best_us, export_us);
  store.value().reset();
  reader.reset();
  std::filesystem::remove_all(dir);
  return 0;
}
