// strider local: the whole service on this machine. Creates (or resumes) a
// run in a database, starts strider-server on 127.0.0.1 (any free port) and
// strider-client processes, shows progress once a second, stops everything
// at the budget (or Ctrl-C), then re-simulates the best genome here and
// prints its gait.
#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/args.hpp"
#include "cli/command_errors.hpp"
#include "cli/command_registry.hpp"
#include "cli/gait_check.hpp"
#include "cli/gait_text.hpp"
#include "cli/install_paths.hpp"
#include "cli/run_settings.hpp"
#include "cli/service_db.hpp"
#include "cli/service_process.hpp"
#include "common/core/sha256.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model_loader.hpp"
#include "common/objective/synthetic_objective.hpp"
#include "common/sim/evaluation.hpp"
#include "common/sim/gait_quality.hpp"
#include "common/sim/ode_runtime.hpp"
#include "server/opt/cmaes_params.hpp"
#include "server/opt/ga_params.hpp"
#include "server/opt/optimizer_factory.hpp"

namespace strider::cli {
namespace {

constexpr const char* kDefaultBudget = "population=100,generations=1000,minutes=8";
// Search settings strider local uses for a model unless told otherwise,
// chosen by strider-bench-search on Homo (docs/optimiser.md "Search"): only
// the GA at a 1 ms step with a fall costing a whole run at the start speed
// found good-quality gaits (2 of 5 seeds at 50,000 evaluations; CMA-ES and
// runs without the penalty none).
constexpr double kLocalDtS = 1e-3;
constexpr double kLocalFallPenalty = 1.0;

constexpr const char* kUsage =
    "usage: strider local (--species NAME | --model FILE | --objective NAME) [--clients N] [--threads T]\n"
    "                     [--budget SPEC] [--seed S] [--optimiser ga|cmaes] [--db FILE [--resume]]\n"
    "                     [-o GENOME_FILE]\n"
    "  runs strider-server on 127.0.0.1 and N strider-client processes here, optimises one run,\n"
    "  and prints the best gait (re-simulated here) and the path of its exported genome file\n"
    "  --species NAME  models/NAME.xml (source tree, installed share/strider/models, ./models)\n"
    "  --model FILE    any model file instead\n"
    "  --objective N   a synthetic objective (sphere, rastrigin, walker): tests the service\n"
    "  --clients N     client processes (default 2: a candidate best is verified by a second client)\n"
    "  --threads T     simulation threads per client (default: cores / clients, at least 1)\n"
    "  --budget SPEC   comma-separated key=value: population=P, generations=G, minutes=M,\n"
    "                  evaluations=E; stops at whichever comes first\n"
    "                  (default population=100,generations=1000,minutes=8; with a --budget,\n"
    "                  population 100 and generations 30, or 1000 if minutes or evaluations given)\n"
    "  --seed S        run seed (default 1)\n"
    "  --optimiser K   ga (default) or cmaes; with cmaes, population=P is the first generation's\n"
    "                  (default 4 + floor(3 ln genes)), doubled at each IPOP restart\n"
    "  --dt S          search time step (default 0.001 s; every best is also re-simulated at half)\n"
    "  --robust E      fitness = worst distance over start speeds x(1-E), x1, x(1+E)\n"
    "  --step-robust   fitness = worst distance at the step and at half the step\n"
    "  --fall-penalty F  a fall scores its distance minus F x start speed x time limit (default 1)\n"
    "  --good-quality-distance M  a gait that stays up is good quality from M metres on\n"
    "                  (default the model's, the method's 15 m)\n"
    "  --db FILE       keep the database (default: a temporary one, deleted at the end)\n"
    "  --resume        continue the newest unfinished run of this species in --db FILE\n"
    "  -o FILE         exported genome (default: a file in the temporary directory)\n"
    "  A run stopped by minutes/evaluations or Ctrl-C is left paused: --resume continues it.\n";

volatile sig_atomic_t g_signal = 0;
extern "C" void on_signal(int signo) { g_signal = signo; }

constexpr CommandErrors kErrors{"local"};
int fail(const std::string& message, int status = 2) { return kErrors.fail(message, status); }

int fail_diagnostics(const Diagnostics& errors) { return kErrors.fail_diagnostics(errors); }

struct Budget {
  int population = 100;
  bool gave_population = false;  // CMA-ES uses its own default otherwise
  int generations = 30;
  std::optional<double> minutes;
  std::optional<long long> evaluations;
};

Result<Budget> parse_budget(const std::string& spec, bool defaulted) {
  Budget b;
  bool gave_generations = false;
  std::stringstream in(spec);
  std::string item;
  auto bad = [&](const std::string& why) {
    return Result<Budget>::failure(Diagnostic{"--budget", 0, "", "", "'" + spec + "': " + why});
  };
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) return bad("'" + item + "' is not key=value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !(v > 0) || v > 1e12) return bad("'" + value + "' is not a positive number");
    const bool integral = v == static_cast<double>(static_cast<long long>(v));
    if (key == "minutes") {
      b.minutes = v;
    } else if (key == "population" || key == "generations" || key == "evaluations") {
      if (!integral) return bad(key + " must be a whole number");
      if (key == "population") {
        if (v < 2 || v > 1e7) return bad("population must be in [2, 10000000]");
        b.population = static_cast<int>(v);
        b.gave_population = true;
      } else if (key == "generations") {
        if (v > 1e8) return bad("generations must be at most 100000000");
        b.generations = static_cast<int>(v);
        gave_generations = true;
      } else {
        b.evaluations = static_cast<long long>(v);
      }
    } else {
      return bad("unknown key '" + key + "' (population, generations, minutes, evaluations)");
    }
  }
  if (!defaulted && !gave_generations && (b.minutes || b.evaluations)) b.generations = 1000;
  return b;
}

int cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

std::vector<std::string> tool_candidates(const std::string& exe_dir, const std::string& tool, const std::string& subdir) {
  return {exe_dir + "/" + tool, exe_dir + "/../" + subdir + "/" + tool, exe_dir + "/../bin/" + tool};
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string log_tail(const std::string& path, std::size_t max_lines = 15) {
  std::stringstream in(read_file(path));
  std::deque<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    lines.push_back(l);
    if (lines.size() > max_lines) lines.pop_front();
  }
  std::string out;
  for (const auto& l : lines) out += "    " + l + "\n";
  return out.empty() ? "    (empty)\n" : out;
}

std::string elapsed_text(double s) {
  char buf[32];
  const long t = static_cast<long>(s);
  std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

// Everything the run needs, whichever way the species was named.
struct Target {
  std::string name;          // model name or objective name
  std::string model_hash;    // models.hash (objective: sha256 of "objective:NAME")
  std::string model_text;
  std::optional<CompiledModel> model;
  std::optional<std::string> objective;
  std::vector<opt::GeneBound> bounds;
};

Result<std::int64_t> create_or_resume_run(const std::string& db, const Target& t, const Budget& budget,
                                          const std::string& kind, std::uint64_t seed, bool resume,
                                          std::string* note) {
  if (resume) {
    auto reader = service::open_reader(db);
    if (!reader.ok()) return reader.errors();
    auto runs = service::list_runs(*reader.value());
    if (!runs.ok()) return runs.errors();
    const std::string key = t.objective ? "objective:" + *t.objective : t.model_hash;
    std::optional<service::RunRow> pick;
    for (const auto& r : runs.value())
      if (r.species_key == key && (r.state == store::RunState::running || r.state == store::RunState::paused ||
                                   r.state == store::RunState::pending))
        pick = r;
    if (!pick)
      return Result<std::int64_t>::failure(
          service::db_error(db, "no unfinished run of '" + t.name + "' to resume (see `strider run list --db " + db + "`)"));
    reader.value().reset();
    if (pick->state == store::RunState::paused) {
      auto store = service::open_store(db);
      if (!store.ok()) return store.errors();
      if (auto r = service::wait(store.value()->set_run_state(pick->id, store::RunState::running)); !r.ok())
        return r.errors();
    }
    *note = "resuming run " + std::to_string(pick->id) + " (" + pick->optimiser_kind + ", population " +
            (pick->population_size > 0 ? std::to_string(pick->population_size) : std::string("default")) +
            ", generations " + std::to_string(pick->max_generations) + ")";
    return pick->id;
  }
  std::string params_text;
  if (kind == "cmaes") {
    opt::CmaesParams params;
    if (budget.gave_population) params.population_size = budget.population;
    params.max_generations = budget.generations;
    params_text = params.to_text();
  } else {
    opt::GaParams params;
    params.population_size = budget.population;
    params.max_generations = budget.generations;
    params_text = params.to_text();
  }
  auto optimiser = opt::create_optimizer(kind, params_text, t.bounds, seed);
  if (!optimiser.ok()) return optimiser.errors();
  auto store = service::open_store(db);
  if (!store.ok()) return store.errors();
  if (auto put = service::wait(store.value()->put_model(t.model_hash, t.name, t.model_text)); !put.ok())
    return put.errors();
  store::RunInfo info;
  info.name = t.name;
  if (t.objective) info.objective = *t.objective; else info.model_hash = t.model_hash;
  info.seed = seed;
  info.ga_params = params_text;
  auto id = service::wait(store.value()->create_run(info, *optimiser.value()));
  if (id.ok())
    *note = "run " + std::to_string(id.value()) + ": " + kind + ", population " +
            std::to_string(optimiser.value()->ask().size()) + (kind == "cmaes" ? " (doubled at each restart)" : "") +
            ", up to " + std::to_string(budget.generations) + " generations, seed " + std::to_string(seed);
  return id;
}

// Waits for the server's "listening on ADDR:PORT" line in its log.
Result<std::string> wait_for_listen(service::ChildProcess& server, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const std::string marker = "listening on ";
  while (std::chrono::steady_clock::now() < deadline && !g_signal) {
    const std::string log = read_file(server.log_path);
    if (const auto at = log.find(marker); at != std::string::npos) {
      const auto start = at + marker.size();
      const auto end = log.find_first_of(" \t\r\n", start);
      if (end != std::string::npos) return log.substr(start, end - start);
    }
    if (server.poll())
      return Result<std::string>::failure(Diagnostic{"strider-server", 0, "", "", server.describe_exit() +
                                                         " before listening; its log (" + server.log_path + "):\n" +
                                                         log_tail(server.log_path)});
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return Result<std::string>::failure(Diagnostic{
      "strider-server", 0, "", "",
      g_signal ? std::string("interrupted while starting") : "no \"listening on\" line within 30 s; its log (" + server.log_path + "):\n" + log_tail(server.log_path)});
}

void print_gait(const Target& t, const store::GenomeRecord& best, const std::string& genome_path) {
  std::printf("\nbest genome: run %lld generation %d individual %d, fitness %s (%s)\n",
              static_cast<long long>(best.run), best.generation, best.index, service::fmt(best.fitness, 10).c_str(),
              best.status.c_str());
  if (t.objective) {
    const auto obj = opt::SyntheticObjective::by_name(*t.objective);
    const double f = obj.value().fitness(best.genes);
    std::printf("re-evaluated   %s (%s)\n", service::fmt(f, 10).c_str(),
                f == best.fitness ? "bit-identical" : "DIFFERS from the stored fitness");
  } else {
    sim::prepare_ode_for_this_thread();
    const auto r = sim::evaluate(*t.model, best.genes, {}, genome_path);
    if (!r.ok()) {
      kErrors.fail_diagnostics(r.errors());
    } else {
      const sim::EvaluationResult& e = r.value();
      std::printf("re-simulated   fitness %s m (%s)\n", service::fmt(e.fitness, 10).c_str(),
                  e.fitness == best.fitness ? "bit-identical to the stored result"
                                            : "DIFFERS from the stored result: the client's build is not this one");
      std::printf("speed          %.4g m/s over %zu whole cycles\n", e.speed_m_s, e.whole_cycles);
      std::printf("cycle time     %.4g s\n", e.cycle_time_s);
      print_stride_lines(e, 15);
      if (e.fell)
        std::printf("fell           yes, at t = %.4g s (%s)\n", e.fall_time_s, e.fall_reason.c_str());
      else
        std::printf("fell           no (stayed up for %.4g s)\n", e.duration_s);
      const std::string quality =
          sim::good_quality(*t.model, e) ? " (good quality: " + sim::describe_good_quality(*t.model) + ")" : "";
      std::printf("distance       %.4g m in %.4g s%s\n", e.distance_m, e.duration_s, quality.c_str());
      if (e.runs > 1)
        std::printf("robust         the worst of %zu runs (start speed x%.4g, step %.4g s)\n", e.runs,
                    e.start_speed_factor, e.dt_s);
      if (const auto check = check_gait(*t.model, best.genes))
        std::printf("half step      %s\n", describe_result(*check).c_str());
    }
  }
  std::printf("genome file    %s\n", genome_path.c_str());
}

int run(const std::vector<std::string>& args) {
  const ParsedArgs a = parse_args(
      args, {{"--species", "--model", "--objective", "--clients", "--threads", "--budget", "--seed", "--db", "-o",
              "--optimiser", "--dt", "--robust", "--fall-penalty", "--good-quality-distance"},
             {"--resume", "--help", "--step-robust"}});
  if (auto stop = check_usage(a, kUsage, {}, kErrors)) return *stop;
  if (a.has("--species") + a.has("--model") + a.has("--objective") != 1)
    return fail(std::string("give exactly one of --species, --model and --objective\n") + kUsage);
  if (a.has("--resume") && !a.has("--db")) return fail("--resume needs --db FILE (the database to continue)");

  const bool budget_defaulted = !a.has("--budget");
  auto budget = parse_budget(a.value("--budget").value_or(kDefaultBudget), budget_defaulted);
  if (!budget.ok()) return fail_diagnostics(budget.errors());
  std::uint64_t seed = 1;
  if (const auto s = a.value("--seed")) {
    const auto v = parse_u64(*s);
    if (!v) return fail("--seed '" + *s + "' is not a seed (a non-negative integer below 2^64)");
    seed = *v;
  }
  const std::string kind = a.value("--optimiser").value_or("ga");
  if (kind != "ga" && kind != "cmaes") return fail("--optimiser '" + kind + "' is not ga or cmaes");
  const int ncores = cores();
  int nclients = 2;  // the server verifies a candidate best on a second client
  if (const auto c = a.value("--clients")) {
    const auto v = parse_u64(*c);
    if (!v || *v < 1 || *v > 256) return fail("--clients '" + *c + "' is not a number of clients in [1, 256]");
    nclients = static_cast<int>(*v);
  }
  int threads = std::max(1, ncores / nclients);
  if (const auto t = a.value("--threads")) {
    const auto v = parse_u64(*t);
    if (!v || *v < 1 || *v > 4096) return fail("--threads '" + *t + "' is not a thread count in [1, 4096]");
    threads = static_cast<int>(*v);
  }

  const std::string exe_dir = executable_dir();
  // The species.
  Target target;
  if (const auto obj = a.value("--objective")) {
    const auto o = opt::SyntheticObjective::by_name(*obj);
    if (!o.ok()) return fail_diagnostics(o.errors());
    target.name = *obj;
    target.objective = *obj;
    target.model_text = "objective:" + *obj;
    target.model_hash = sha256_hex(target.model_text);
    target.bounds = opt::synthetic_genome_bounds();
  } else {
    std::string path;
    if (const auto m = a.value("--model")) {
      path = *m;
    } else {
      const auto candidates = model_candidates(exe_dir, *a.value("--species"));
      const auto found = first_existing(candidates);
      if (!found)
        return fail("no model for species '" + *a.value("--species") + "'; looked for " + joined(candidates) +
                        " (or give --model FILE)",
                    1);
      path = *found;
    }
    auto model = load_model_file(path);
    if (!model.ok()) return fail_diagnostics(model.errors());
    auto settings = run_settings(a, "strider local");
    if (!settings.ok()) return fail(settings.errors().front().message);
    ModelVariant& v = settings.value();
    if (!v.dt_s) {
      v.dt_s = kLocalDtS;
      v.reason += " (default --dt 0.001)";
    }
    if (!v.fall_penalty_fraction) {
      v.fall_penalty_fraction = kLocalFallPenalty;
      v.reason += " (default --fall-penalty 1)";
    }
    model = make_model_variant(model.value(), v);
    if (!model.ok()) return fail_diagnostics(model.errors());
    target.model = std::move(model).value();
    target.name = target.model->name;
    target.model_hash = target.model->content_hash;
    target.model_text = target.model->text;
    const genome::GenomeLayout layout(*target.model);
    target.bounds = layout.all_bounds();
    std::printf("model          %s (%s, %zu genes)\n", path.c_str(), target.model_hash.substr(0, 12).c_str(),
                layout.gene_count());
  }

  // The executables.
  const auto server_candidates = tool_candidates(exe_dir, "strider-server", "server");
  const auto client_candidates = tool_candidates(exe_dir, "strider-client", "client");
  const auto server_bin = first_existing(server_candidates);
  const auto client_bin = first_existing(client_candidates);
  if (!server_bin || !client_bin)
    return fail(std::string("cannot find ") + (!server_bin ? "strider-server" : "strider-client") + " (looked in " +
                    joined(!server_bin ? server_candidates : client_candidates) +
                    "); build it: cmake --build BUILD_DIR --target strider-server strider-client",
                1);

  // Working directory (logs, temporary database, default genome file).
  const char* tmp_env = std::getenv("TMPDIR");
  std::string work = std::string(tmp_env && *tmp_env ? tmp_env : "/tmp") + "/strider-local-XXXXXX";
  std::vector<char> work_buf(work.begin(), work.end());
  work_buf.push_back('\0');
  if (!::mkdtemp(work_buf.data())) return fail("cannot create a temporary directory under " + dirname_of(work), 1);
  work = work_buf.data();
  const bool temporary_db = !a.has("--db");
  const std::string db = temporary_db ? work + "/local.db" : *a.value("--db");
  if (a.has("--resume") && !service::file_exists(db)) return fail("--resume: no database '" + db + "'", 1);
  const std::string genome_path = a.value("-o").value_or(work + "/" + service::lower(target.name) + "-best.genome");

  std::string note;
  auto run_id = create_or_resume_run(db, target, budget.value(), kind, seed, a.has("--resume"), &note);
  if (!run_id.ok()) return fail_diagnostics(run_id.errors());
  const std::int64_t id = run_id.value();
  int max_generations = budget.value().generations;
  {
    auto reader = service::open_reader(db);
    if (!reader.ok()) return fail_diagnostics(reader.errors());
    auto row = service::find_run(*reader.value(), id);
    if (!row.ok()) return fail_diagnostics(row.errors());
    max_generations = row.value().max_generations;
  }
  std::printf("database       %s%s\n", db.c_str(), temporary_db ? " (temporary)" : "");
  std::printf("%s\n", note.c_str());

  // Signals: stop cleanly. Installed before any child exists.
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(s, &sa, nullptr);

  service::ChildProcess server;
  std::vector<service::ChildProcess> clients;
  auto all_children = [&] {
    std::vector<service::ChildProcess*> v{&server};
    for (auto& c : clients) v.push_back(&c);
    return v;
  };
  std::string failure;
  std::string stop_reason;

  auto srv = service::spawn({*server_bin, "--db", db, "--listen", "127.0.0.1:0"}, "strider-server",
                            work + "/server.log");
  if (!srv.ok()) return fail_diagnostics(srv.errors());
  server = std::move(srv).value();
  auto listen = wait_for_listen(server, std::chrono::seconds(30));
  if (!listen.ok()) {
    service::stop_all(all_children(), std::chrono::seconds(5));
    return fail_diagnostics(listen.errors());
  }
  std::printf("server         %s (pid %d, log %s)\n", listen.value().c_str(), static_cast<int>(server.pid),
              server.log_path.c_str());
  for (int i = 0; i < nclients; ++i) {
    auto c = service::spawn({*client_bin, "--connect", listen.value(), "--threads", std::to_string(threads)},
                            "strider-client " + std::to_string(i + 1), work + "/client-" + std::to_string(i + 1) + ".log");
    if (!c.ok()) {
      service::stop_all(all_children(), std::chrono::seconds(5));
      return fail_diagnostics(c.errors());
    }
    clients.push_back(std::move(c).value());
  }
  std::printf("clients        %d x %d thread(s) (logs %s/client-*.log)\n", nclients, threads, work.c_str());
  const bool default_population = kind == "cmaes" && !budget.value().gave_population;
  std::string budget_text =
      "population " +
      (default_population ? std::string("CMA-ES default") : std::to_string(budget.value().population)) +
      ", generations " + std::to_string(budget.value().generations);
  if (budget.value().minutes) budget_text += ", " + service::fmt(*budget.value().minutes, 4) + " min";
  if (budget.value().evaluations) budget_text += ", " + std::to_string(*budget.value().evaluations) + " evaluations";
  std::printf("budget         %s; Ctrl-C stops early\n\n", budget_text.c_str());
  std::fflush(stdout);

  // Progress loop.
  const bool tty = ::isatty(STDOUT_FILENO);
  const auto start = std::chrono::steady_clock::now();
  auto reader = service::open_reader(db);
  if (!reader.ok()) failure = to_string(reader.errors());
  std::deque<std::pair<double, long long>> samples;  // (elapsed s, evaluations): own rate if no heartbeat
  int last_printed_generation = -1;
  double last_plain_s = -1e9;
  store::RunState final_state = store::RunState::running;
  for (int tick = 0; failure.empty(); ++tick) {
    if (g_signal) {
      stop_reason = std::string("interrupted (") + strsignal(g_signal) + ")";
      break;
    }
    if (server.poll()) {
      failure = "strider-server " + server.describe_exit() + "; its log (" + server.log_path + "):\n" +
                log_tail(server.log_path);
      break;
    }
    bool any_client = false;
    for (auto& c : clients) any_client = !c.poll() || any_client;
    if (!any_client) {
      failure = "every strider-client has exited; the log of the first (" + clients.front().log_path + "):\n" +
                log_tail(clients.front().log_path);
      break;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (tick % 5 == 0) {  // every second (ticks of 200 ms)
      auto st = reader.value()->run_status(id);
      auto live = service::live_view(*reader.value(), service::now_ms());
      if (!st.ok() || !live.ok()) {
        failure = to_string(st.ok() ? live.errors() : st.errors());
        break;
      }
      const store::RunStatus& s = st.value();
      final_state = s.state;
      samples.emplace_back(elapsed, s.evaluations);
      while (samples.size() > 6) samples.pop_front();
      double rate = 0;
      const store::RunLiveStats* rl = live.value().run(id);
      if (rl) rate = rl->evaluations_per_s;
      else if (samples.size() > 1 && samples.back().first > samples.front().first)
        rate = static_cast<double>(samples.back().second - samples.front().second) /
               (samples.back().first - samples.front().first);
      const long long nclients_connected =
          live.value().server_running ? live.value().heartbeat->clients_connected : 0;
      char line[256];
      std::snprintf(line, sizeof line,
                    "gen %d/%d  done %d/%d  best %s  mean %s  evals %lld  eval/s %.1f  clients %lld  elapsed %s",
                    s.generation, max_generations, s.generation_evaluated, s.population,
                    service::fmt(s.best_fitness, 5).c_str(), service::fmt(s.last_mean_fitness, 5).c_str(),
                    static_cast<long long>(s.evaluations), rate, nclients_connected, elapsed_text(elapsed).c_str());
      if (tty) {
        std::printf("\r\033[K%s", line);
      } else if (s.generation != last_printed_generation || elapsed - last_plain_s >= 10) {
        std::printf("%s\n", line);
        last_printed_generation = s.generation;
        last_plain_s = elapsed;
      }
      std::fflush(stdout);
      if (s.state == store::RunState::done || s.state == store::RunState::cancelled) {
        stop_reason = "run " + std::string(store::to_string(s.state));
        break;
      }
      if (s.state == store::RunState::paused) {
        stop_reason = "run paused by someone else";
        break;
      }
      if (budget.value().evaluations && s.evaluations >= *budget.value().evaluations) {
        stop_reason = "evaluation budget reached";
        break;
      }
    }
    if (budget.value().minutes && elapsed >= *budget.value().minutes * 60) {
      stop_reason = "time budget reached";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (tty) std::printf("\n");
  if (reader.ok()) reader.value().reset();

  std::printf("stopping       %s\n", failure.empty() ? stop_reason.c_str() : "after an error");
  std::fflush(stdout);
  service::stop_all(all_children(), std::chrono::seconds(5));
  if (!failure.empty()) {
    std::fprintf(stderr, "strider local: %s", failure.c_str());
    if (failure.back() != '\n') std::fprintf(stderr, "\n");
    std::fprintf(stderr, "strider local: database and logs kept in %s\n", temporary_db ? work.c_str() : db.c_str());
    return 1;
  }

  // A run stopped before the GA finished stays resumable but idle.
  if (final_state == store::RunState::running || final_state == store::RunState::pending) {
    auto st = service::open_store(db);
    if (st.ok()) (void)service::wait(st.value()->set_run_state(id, store::RunState::paused));
  }
  std::optional<store::GenomeRecord> best;
  {
    auto r2 = service::open_reader(db);
    if (!r2.ok()) return fail_diagnostics(r2.errors());
    auto b = r2.value()->best_genome(id);
    if (!b.ok()) return fail_diagnostics(b.errors());
    best = b.value();
  }
  if (!best) {
    std::printf("no genome was evaluated\n");
  } else {
    std::ofstream out(genome_path, std::ios::binary | std::ios::trunc);
    out << service::export_genome_text(*best);
    out.close();
    if (!out) return fail("cannot write '" + genome_path + "'", 1);
    print_gait(target, *best, genome_path);
  }
  for (const auto* c : all_children()) std::remove(c->log_path.c_str());
  if (temporary_db)
    for (const char* suffix : {"", "-wal", "-shm"}) std::remove((db + suffix).c_str());
  else
    std::printf("database       %s (run %lld; add --db %s --resume to continue it)\n", db.c_str(),
                static_cast<long long>(id), db.c_str());
  ::rmdir(work.c_str());  // only if empty: a genome file written there keeps it
  std::fflush(stdout);
  return g_signal ? 128 + g_signal : 0;
}

const bool kRegistered = register_command(
    {"local", "optimise one species on this machine: server + clients, live progress, best gait", &run});

}  // namespace
}  // namespace strider::cli
