#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// What the database subcommands (run, status, best, export, local) share:
// opening the store, listing runs with their species and optimiser, the
// server's liveness, number formatting.
//
// Several processes use one database file: the server (writer thread) and
// any number of `strider` commands. SqliteDb::open sets a 10 s busy timeout
// and writers take BEGIN IMMEDIATE, so a CLI write waits for the server's
// current batch instead of failing.
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_errors.hpp"
#include "cli/json_output.hpp"
#include "common/core/exact_number.hpp"
#include "common/core/result.hpp"
#include "common/genome/genome_file.hpp"
#include "server/store/genome_blob.hpp"
#include "server/store/store.hpp"
#include "server/store/store_reader.hpp"

namespace strider::cli::service {

// A heartbeat older than this means the server is not running (it writes
// one a second).
inline constexpr std::int64_t kHeartbeatFreshMs = 5000;

inline std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

inline bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

inline Diagnostic db_error(const std::string& path, std::string message) {
  return Diagnostic{path, 0, "", "", std::move(message)};
}

// Read-only access; the file must exist (never creates an empty database).
inline Result<std::unique_ptr<store::StoreReader>> open_reader(const std::string& path) {
  if (!file_exists(path))
    return Result<std::unique_ptr<store::StoreReader>>::failure(db_error(path, "no such database file"));
  return store::StoreReader::open(path);
}

// Read-write access (creates the file and schema if needed). Without crash
// recovery: a server may be running on the file, and its outstanding leases
// are live; only the server recovers them when it starts.
inline Result<std::unique_ptr<store::Store>> open_store(const std::string& path) {
  store::StoreOptions options;
  options.recover_leases = false;
  return store::Store::open(path, std::move(options));
}

// Waits for a store write; the future fires after COMMIT.
inline store::WriteResult wait(std::future<store::WriteResult> f) { return f.get(); }

inline std::optional<std::int64_t> parse_run_id(const std::string& text) {
  if (text.empty() || text.size() > 18) return std::nullopt;
  for (char c : text)
    if (c < '0' || c > '9') return std::nullopt;
  const long long v = std::stoll(text);
  if (v <= 0) return std::nullopt;
  return v;
}

inline std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

using RunRow = store::RunRow;

// Every run (or only `only`), in id order.
inline Result<std::vector<RunRow>> list_runs(store::StoreReader& reader, std::optional<std::int64_t> only = {}) {
  return reader.run_rows(only);
}

inline Result<RunRow> find_run(store::StoreReader& reader, std::int64_t id) {
  auto rows = list_runs(reader, id);
  if (!rows.ok()) return rows.errors();
  if (rows.value().empty())
    return Result<RunRow>::failure(db_error(reader.db().path(), "no run " + std::to_string(id)));
  return rows.value().front();
}

// The genomes of the run's last completed generation with their fitness,
// best first (fitness descending, then index); rejected results left out.
// Empty if no generation has completed.
inline Result<std::vector<std::pair<double, std::vector<double>>>> last_completed_generation(
    store::StoreReader& reader, std::int64_t run, int* generation_out) {
  using Out = std::vector<std::pair<double, std::vector<double>>>;
  auto g = reader.db().prepare("SELECT max(idx) FROM generations WHERE run = ? AND completed_ms IS NOT NULL");
  if (!g.ok()) return g.errors();
  auto grow = g.value().bind(1, run).step();
  if (!grow.ok()) return grow.errors();
  if (!grow.value() || g.value().is_null(0)) return Out{};
  const int generation = static_cast<int>(g.value().column_int64(0));
  if (generation_out) *generation_out = generation;
  auto st = reader.db().prepare(
      "SELECT idx, fitness, genome FROM individuals WHERE run = ? AND generation = ? AND fitness IS NOT NULL "
      "AND status != 'rejected' ORDER BY fitness DESC, idx ASC");
  if (!st.ok()) return st.errors();
  st.value().bind(1, run).bind(2, generation);
  Out out;
  for (;;) {
    auto row = st.value().step();
    if (!row.ok()) return row.errors();
    if (!row.value()) break;
    const std::string where = "run " + std::to_string(run) + " generation " + std::to_string(generation) +
                              " individual " + std::to_string(st.value().column_int64(0));
    auto genes = store::decode_genome(st.value().column_blob(2), where);
    if (!genes.ok()) return genes.errors();
    out.emplace_back(st.value().column_double(1), std::move(genes).value());
  }
  return out;
}

// The server's liveness as `strider status` reports it.
struct LiveView {
  bool server_running = false;
  std::optional<store::ServerHeartbeat> heartbeat;
  std::int64_t age_ms = 0;  // since the last heartbeat

  const store::RunLiveStats* run(std::int64_t id) const {
    if (!server_running || !heartbeat) return nullptr;
    for (const auto& r : heartbeat->runs)
      if (r.run == id && r.updated_ms + kHeartbeatFreshMs >= heartbeat->updated_ms) return &r;
    return nullptr;
  }
};

inline Result<LiveView> live_view(store::StoreReader& reader, std::int64_t now) {
  auto hb = reader.server_heartbeat();
  if (!hb.ok()) return hb.errors();
  LiveView v;
  v.heartbeat = hb.value();
  if (v.heartbeat) {
    v.age_ms = now - v.heartbeat->updated_ms;
    v.server_running = v.age_ms <= kHeartbeatFreshMs;
  }
  return v;
}

// A stored genome as a genome file (common/genome/genome_file.hpp): "#"
// lines naming the run, generation, index, status and fitness, then the genes.
inline std::string export_genome_text(const store::GenomeRecord& g) {
  return "# strider genome\n# run " + std::to_string(g.run) + " generation " + std::to_string(g.generation) +
         " index " + std::to_string(g.index) + " status " + g.status + "\n# fitness " + exact_number(g.fitness) +
         "\n# genes " + std::to_string(g.genes.size()) + "\n" + genome::format_genome(g.genes);
}

// "%.*g" without trailing noise, or "-" for a missing value.
inline std::string fmt(std::optional<double> v, int precision = 6) {
  if (!v) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", precision, *v);
  return buf;
}

}  // namespace strider::cli::service
