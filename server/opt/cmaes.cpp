#include "server/opt/cmaes.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>

#include "common/core/byte_codec.hpp"
#include "server/opt/optimizer_state.hpp"

namespace strider::opt {
namespace {

constexpr std::uint32_t kCmaesVersion = 1;
constexpr std::uint32_t kMaxGenes = 4096;  // C is n x n doubles
// A step this many box widths long means sigma has diverged: restart.
constexpr double kMaxStepBoxes = 1e8;

Diagnostic cmaes_error(std::string element, std::string message) {
  return Diagnostic{"cmaes", 0, std::move(element), "", std::move(message)};
}

// Brings a normalised coordinate into [0, 1].
double repair(double u, BoundaryMode mode) {
  if (u >= 0.0 && u <= 1.0) return u;
  if (mode == BoundaryMode::clamp) return std::clamp(u, 0.0, 1.0);
  double v = std::fmod(u, 2.0);  // reflection is periodic with period 2
  if (v < 0.0) v += 2.0;
  return v > 1.0 ? 2.0 - v : v;
}

// Strategy constants for n genes and population lambda (Hansen's tutorial
// defaults, positive weights). A pure function of (n, lambda), so they are
// recomputed on restore rather than stored.
struct Strategy {
  int lambda = 0;
  int mu = 0;
  Eigen::VectorXd weights;  // mu, descending, sum 1
  double mueff = 0, cc = 0, cs = 0, c1 = 0, cmu = 0, damps = 0, chi_n = 0;
  double step_cap = 0;      // Mahalanobis cap of a repaired step
  int eigen_interval = 1;   // updates between decompositions of C
  int tol_fun_generations = 0;
};

Strategy strategy(int n_genes, int lambda) {
  Strategy s;
  const double n = n_genes;
  s.lambda = lambda;
  s.mu = lambda / 2;
  s.weights.resize(s.mu);
  for (int i = 0; i < s.mu; ++i) s.weights[i] = std::log((lambda + 1) / 2.0) - std::log(i + 1.0);
  s.weights /= s.weights.sum();
  s.mueff = 1.0 / s.weights.squaredNorm();
  s.cc = (4.0 + s.mueff / n) / (n + 4.0 + 2.0 * s.mueff / n);
  s.cs = (s.mueff + 2.0) / (n + s.mueff + 5.0);
  s.c1 = 2.0 / ((n + 1.3) * (n + 1.3) + s.mueff);
  s.cmu = std::min(1.0 - s.c1, 2.0 * (s.mueff - 2.0 + 1.0 / s.mueff) / ((n + 2.0) * (n + 2.0) + s.mueff));
  s.damps = 1.0 + 2.0 * std::max(0.0, std::sqrt((s.mueff - 1.0) / (n + 1.0)) - 1.0) + s.cs;
  s.chi_n = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
  s.step_cap = std::sqrt(n) + 2.0 * n / (n + 2.0);
  // Decomposing C costs O(n^3); C changes by about (c1 + cmu) per update,
  // so a lag of 1 / (10 n (c1 + cmu)) updates costs nothing in progress.
  s.eigen_interval = std::max(1, static_cast<int>(std::floor(1.0 / (10.0 * n * (s.c1 + s.cmu)))));
  s.tol_fun_generations = 10 + static_cast<int>(std::ceil(30.0 * n / lambda));
  return s;
}

}  // namespace

Cmaes::Cmaes(CmaesParams params, std::vector<GeneBound> bounds, std::uint64_t seed)
    : GenerationalOptimizer(std::move(bounds), seed), params_(std::move(params)) {}

double Cmaes::normalised(std::size_t gene, double value) const {
  return (value - bounds_[gene].lo) / bounds_[gene].range();
}

double Cmaes::gene_value(std::size_t gene, double u) const {
  return std::clamp(bounds_[gene].lo + u * bounds_[gene].range(), bounds_[gene].lo, bounds_[gene].hi);
}

void Cmaes::begin_restart(int restart, int first_generation, const std::vector<double>* mean_genome) {
  const int n = genes();
  restart_ = restart;
  restart_generation_ = first_generation;
  mean_.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto g = static_cast<std::size_t>(i);
    mean_[i] = mean_genome ? std::clamp(normalised(g, (*mean_genome)[g]), 0.0, 1.0) : rng_.uniform01();
  }
  sigma_ = params_.sigma0_fraction;
  c_ = Eigen::MatrixXd::Identity(n, n);
  b_ = Eigen::MatrixXd::Identity(n, n);
  d_ = Eigen::VectorXd::Ones(n);
  ps_ = Eigen::VectorXd::Zero(n);
  pc_ = Eigen::VectorXd::Zero(n);
  decomposed_at_ = 0;
  recent_best_.clear();
}

void Cmaes::sample_generation(const std::vector<double>* first_genome) {
  const int n = genes();
  const int lambda = params_.population_of_restart(n, restart_);
  population_.assign(static_cast<std::size_t>(lambda), Candidate{});
  tally_.told = 0;
  Eigen::VectorXd z(n), x(n);
  for (int k = 0; k < lambda; ++k) {
    Candidate& c = population_[static_cast<std::size_t>(k)];
    c.index = k;
    if (k == 0 && first_genome) {
      c.genes = *first_genome;
      continue;
    }
    for (int i = 0; i < n; ++i) z[i] = rng_.normal();
    x = mean_ + sigma_ * (b_ * d_.cwiseProduct(z));
    c.genes.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      c.genes[static_cast<std::size_t>(i)] = gene_value(static_cast<std::size_t>(i), repair(x[i], params_.boundary));
  }
}

Result<Cmaes> Cmaes::create(const CmaesParams& params, std::vector<GeneBound> bounds, std::uint64_t seed,
                            const std::vector<std::vector<double>>& initial) {
  Diagnostics d = params.validate();
  Diagnostics b = check_bounds(bounds, "cmaes", kMaxGenes);
  d.insert(d.end(), b.begin(), b.end());
  if (b.empty() && params.validate().empty()) {
    const int n = static_cast<int>(bounds.size());
    const long long last = static_cast<long long>(params.initial_population(n)) << params.max_restarts;
    if (last > kCmaesMaxPopulation)
      d.push_back(Diagnostic{"cmaes params", 0, "", "max_restarts",
                             "the last restart's population " + std::to_string(params.initial_population(n)) +
                                 " x 2^" + std::to_string(params.max_restarts) + " exceeds " +
                                 std::to_string(kCmaesMaxPopulation)});
  }
  for (std::size_t i = 0; i < initial.size() && b.empty(); ++i) {
    if (initial[i].size() != bounds.size())
      d.push_back(cmaes_error("initial genome " + std::to_string(i), "has " + std::to_string(initial[i].size()) +
                                                                         " genes, expected " +
                                                                         std::to_string(bounds.size())));
    else if (!inside(initial[i], bounds))
      d.push_back(cmaes_error("initial genome " + std::to_string(i), "has a gene outside its bounds"));
  }
  if (!d.empty()) return d;
  Cmaes es(params, std::move(bounds), seed);
  const std::vector<double>* first = initial.empty() ? nullptr : &initial[0];
  es.begin_restart(0, 0, first);
  es.sample_generation(first);
  return es;
}

// One CMA-ES update from the complete current generation. Pure: done() and
// advance() both call it and get the same bits.
Cmaes::Update Cmaes::next_distribution() const {
  const int n = genes();
  const Strategy s = strategy(n, static_cast<int>(population_.size()));
  std::vector<int> order(population_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return *population_[static_cast<std::size_t>(a)].fitness > *population_[static_cast<std::size_t>(b)].fitness;
  });

  // Steps of the mu best, y = (x - m) / sigma, from the evaluated points.
  Eigen::MatrixXd y(n, s.mu);
  for (int k = 0; k < s.mu; ++k) {
    const Candidate& c = population_[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
    for (int i = 0; i < n; ++i) {
      const auto g = static_cast<std::size_t>(i);
      y(i, k) = (normalised(g, c.genes[g]) - mean_[i]) / sigma_;
    }
    const double length = (b_.transpose() * y.col(k)).cwiseQuotient(d_).norm();  // |C^-1/2 y|
    if (length > s.step_cap) y.col(k) *= s.step_cap / length;
  }
  const Eigen::VectorXd step = y * s.weights;

  Update u;
  u.mean = (mean_ + sigma_ * step).cwiseMax(0.0).cwiseMin(1.0);  // inside already, up to rounding
  const Eigen::VectorXd whitened = b_ * (b_.transpose() * step).cwiseQuotient(d_);  // C^-1/2 step
  u.ps = (1.0 - s.cs) * ps_ + std::sqrt(s.cs * (2.0 - s.cs) * s.mueff) * whitened;
  const int updates = generation_ - restart_generation_ + 1;  // including this one
  const double ps_norm = u.ps.norm();
  const bool hsig = ps_norm / std::sqrt(1.0 - std::pow(1.0 - s.cs, 2.0 * updates)) / s.chi_n < 1.4 + 2.0 / (n + 1.0);
  u.pc = (1.0 - s.cc) * pc_ + (hsig ? std::sqrt(s.cc * (2.0 - s.cc) * s.mueff) : 0.0) * step;

  // C: rank-one and rank-mu updates, computed on the upper triangle and
  // mirrored so that C stays exactly symmetric.
  const double keep = 1.0 - s.c1 - s.cmu + (hsig ? 0.0 : s.c1 * s.cc * (2.0 - s.cc));
  u.c.resize(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) {
      double rank_mu = 0.0;
      for (int k = 0; k < s.mu; ++k) rank_mu += s.weights[k] * y(i, k) * y(j, k);
      u.c(i, j) = keep * c_(i, j) + s.c1 * u.pc[i] * u.pc[j] + s.cmu * rank_mu;
      u.c(j, i) = u.c(i, j);
    }
  u.sigma = sigma_ * std::exp((s.cs / s.damps) * (ps_norm / s.chi_n - 1.0));

  u.b = b_;
  u.d = d_;
  u.decomposed_at = decomposed_at_;
  if (!u.c.allFinite() || !u.ps.allFinite() || !u.pc.allFinite() || !std::isfinite(u.sigma) || !(u.sigma > 0.0)) {
    u.stop = "numerical trouble (non-finite distribution)";
    return u;
  }
  if (updates - decomposed_at_ >= s.eigen_interval) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(u.c);
    if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0) || !eig.eigenvectors().allFinite()) {
      u.stop = "covariance matrix is no longer positive definite";
      return u;
    }
    u.b = eig.eigenvectors();
    u.d = eig.eigenvalues().cwiseSqrt();
    u.decomposed_at = updates;
  }

  // Stop criteria, first match wins.
  double lo = population_[0].fitness.value(), hi = lo;
  for (const auto& c : population_) {
    lo = std::min(lo, *c.fitness);
    hi = std::max(hi, *c.fitness);
  }
  const int history = static_cast<int>(recent_best_.size()) + 1;  // with this generation's best
  if (history >= s.tol_fun_generations) {
    const std::size_t window = static_cast<std::size_t>(s.tol_fun_generations) - 1;  // earlier generations
    for (std::size_t k = recent_best_.size() - window; k < recent_best_.size(); ++k) {
      lo = std::min(lo, recent_best_[k]);
      hi = std::max(hi, recent_best_[k]);
    }
    if (hi - lo < params_.tol_fun) {
      u.stop = "tol_fun: fitness range " + exact_number(hi - lo) + " over " + std::to_string(s.tol_fun_generations) +
               " generations";
      return u;
    }
  }
  bool small = true;
  for (int i = 0; i < n && small; ++i)
    small = u.sigma * std::max(std::abs(u.pc[i]), std::sqrt(u.c(i, i))) < params_.tol_x;
  if (small) {
    u.stop = "tol_x: steps below " + exact_number(params_.tol_x);
    return u;
  }
  const double ratio = u.d.maxCoeff() / u.d.minCoeff();
  if (ratio * ratio > params_.max_condition) {
    u.stop = "condition number " + exact_number(ratio * ratio) + " above max_condition";
    return u;
  }
  if (u.sigma * u.d.maxCoeff() > kMaxStepBoxes) u.stop = "step size diverged";
  return u;
}

bool Cmaes::done() const {
  if (!generation_complete()) return false;
  if (generation_ + 1 >= params_.max_generations) return true;
  return restart_ >= params_.max_restarts && !next_distribution().stop.empty();
}

Result<int> Cmaes::advance() {
  if (!generation_complete())
    return Result<int>::failure(cmaes_error("generation " + std::to_string(generation_),
                                            std::to_string(population_.size() - static_cast<std::size_t>(tally_.told)) +
                                                " individuals still have no fitness"));
  if (generation_ + 1 >= params_.max_generations)
    return Result<int>::failure(cmaes_error("generation " + std::to_string(generation_), "the run is done"));
  Update u = next_distribution();
  if (!u.stop.empty() && restart_ >= params_.max_restarts)
    return Result<int>::failure(cmaes_error("generation " + std::to_string(generation_), "the run is done"));
  ++generation_;
  if (!u.stop.empty()) {
    begin_restart(restart_ + 1, generation_, nullptr);
  } else {
    mean_ = std::move(u.mean);
    ps_ = std::move(u.ps);
    pc_ = std::move(u.pc);
    c_ = std::move(u.c);
    b_ = std::move(u.b);
    d_ = std::move(u.d);
    sigma_ = u.sigma;
    decomposed_at_ = u.decomposed_at;
    double gen_best = population_[0].fitness.value();
    for (const auto& c : population_) gen_best = std::max(gen_best, *c.fitness);
    recent_best_.push_back(gen_best);
    const Strategy s = strategy(genes(), static_cast<int>(population_.size()));
    const auto keep = static_cast<std::ptrdiff_t>(s.tol_fun_generations);
    if (static_cast<std::ptrdiff_t>(recent_best_.size()) > keep)
      recent_best_.erase(recent_best_.begin(), recent_best_.end() - keep);
  }
  sample_generation(nullptr);
  return generation_;
}

// Layout: "STROPT1\0", str "cmaes", u32 version, str params text, u64 seed,
// u32 genes n, n x (f64 lo, f64 hi), 4 x u64 rng, u8 has_spare, f64 spare,
// u32 generation, u32 restart, u32 restart_generation, u32 decomposed_at,
// f64 sigma, n x f64 mean, n x f64 p_sigma, n x f64 p_c, n*n x f64 C
// (column-major), n*n x f64 B, n x f64 D, u32 recent, recent x f64 best
// fitness, u32 population, population x (n x f64 genes, u8 told, f64
// fitness), u8 has_best [u32 gen, u32 index, f64 fitness, n x f64 genes],
// u64 evaluations. Nothing may follow.
std::vector<std::uint8_t> Cmaes::save_state() const {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  write_state_header(w, kind(), kCmaesVersion, params_.to_text(), seed_, bounds_);
  write_rng(w, rng_);
  w.u32(static_cast<std::uint32_t>(generation_));
  w.u32(static_cast<std::uint32_t>(restart_));
  w.u32(static_cast<std::uint32_t>(restart_generation_));
  w.u32(static_cast<std::uint32_t>(decomposed_at_));
  w.f64(sigma_);
  for (const Eigen::VectorXd* v : {&mean_, &ps_, &pc_})
    for (Eigen::Index i = 0; i < v->size(); ++i) w.f64((*v)[i]);
  for (const Eigen::MatrixXd* m : {&c_, &b_})
    for (Eigen::Index i = 0; i < m->size(); ++i) w.f64(m->data()[i]);
  for (Eigen::Index i = 0; i < d_.size(); ++i) w.f64(d_[i]);
  w.u32(static_cast<std::uint32_t>(recent_best_.size()));
  for (double f : recent_best_) w.f64(f);
  write_population(w, population_);
  write_best(w, tally_.best);
  w.u64(static_cast<std::uint64_t>(tally_.evaluations));
  return out;
}

Result<Cmaes> Cmaes::restore(std::span<const std::uint8_t> bytes) {
  ByteCursor r(bytes);
  auto fail = [&](const std::string& what) {
    return Result<Cmaes>::failure(Diagnostic{"cmaes state", 0, "byte " + std::to_string(r.position()), "", what});
  };
  std::string params_text;
  std::uint64_t seed = 0;
  std::uint32_t n_genes = 0;
  if (auto why = read_state_start(r, "cmaes", "CMA-ES", kCmaesVersion, params_text, seed, n_genes); !why.empty())
    return fail(why);
  Result<CmaesParams> params = CmaesParams::from_text(params_text, "cmaes state params");
  if (!params) return params.errors();
  if (n_genes == 0 || n_genes > kMaxGenes) return fail("implausible gene count " + std::to_string(n_genes));
  const std::size_t n = n_genes;
  // Everything of size n x n must fit in what is left before it is allocated.
  if (r.remaining() < 16 * n + 2 * 8 * n * n) return fail("truncated: too short for " + std::to_string(n) + " genes");
  std::vector<GeneBound> bounds;
  if (auto why = read_bounds(r, n_genes, bounds); !why.empty()) return fail(why);
  if (Diagnostics d = check_bounds(bounds, "cmaes", kMaxGenes); !d.empty()) return d;

  Cmaes es(params.value(), std::move(bounds), seed);
  const CmaesParams& p = es.params_;
  const int ni = static_cast<int>(n);
  if ((static_cast<long long>(p.initial_population(ni)) << p.max_restarts) > kCmaesMaxPopulation)
    return fail("parameters allow a population above " + std::to_string(kCmaesMaxPopulation));
  if (auto why = read_rng(r, es.rng_); !why.empty()) return fail(why);

  std::uint32_t generation = 0, restart = 0, restart_generation = 0, decomposed_at = 0;
  if (!r.u32(generation) || !r.u32(restart) || !r.u32(restart_generation) || !r.u32(decomposed_at))
    return fail("truncated in the generation counters");
  if (generation >= static_cast<std::uint32_t>(p.max_generations))
    return fail("generation " + std::to_string(generation) + " is past max_generations");
  if (restart > static_cast<std::uint32_t>(p.max_restarts))
    return fail("restart " + std::to_string(restart) + " is past max_restarts");
  if (restart_generation > generation || restart_generation < restart)
    return fail("restart began at generation " + std::to_string(restart_generation) + ", inconsistent with generation " +
                std::to_string(generation) + " and restart " + std::to_string(restart));
  if (decomposed_at > generation - restart_generation)
    return fail("covariance decomposed " + std::to_string(decomposed_at) + " updates into a restart of " +
                std::to_string(generation - restart_generation));
  es.generation_ = static_cast<int>(generation);
  es.restart_ = static_cast<int>(restart);
  es.restart_generation_ = static_cast<int>(restart_generation);
  es.decomposed_at_ = static_cast<int>(decomposed_at);

  if (!r.f64(es.sigma_)) return fail("truncated at sigma");
  if (!(std::isfinite(es.sigma_) && es.sigma_ > 0.0)) return fail("sigma " + exact_number(es.sigma_) + " is not finite and > 0");
  auto read_vector = [&](Eigen::VectorXd& v) {
    v.resize(ni);
    for (int i = 0; i < ni; ++i)
      if (!r.f64(v[i])) return false;
    return true;
  };
  auto read_matrix = [&](Eigen::MatrixXd& m) {
    m.resize(ni, ni);
    for (Eigen::Index i = 0; i < m.size(); ++i)
      if (!r.f64(m.data()[i])) return false;
    return true;
  };
  if (!read_vector(es.mean_)) return fail("truncated in the mean");
  for (int i = 0; i < ni; ++i)
    if (!(es.mean_[i] >= 0.0 && es.mean_[i] <= 1.0)) return fail("mean of gene " + std::to_string(i) + " is outside [0, 1]");
  if (!read_vector(es.ps_) || !read_vector(es.pc_)) return fail("truncated in the evolution paths");
  if (!es.ps_.allFinite() || !es.pc_.allFinite()) return fail("an evolution path is not finite");
  if (!read_matrix(es.c_)) return fail("truncated in the covariance matrix");
  if (!es.c_.allFinite()) return fail("the covariance matrix is not finite");
  for (int j = 0; j < ni; ++j) {
    if (!(es.c_(j, j) > 0.0)) return fail("covariance matrix diagonal " + std::to_string(j) + " is not > 0");
    for (int i = 0; i < j; ++i)
      if (es.c_(i, j) != es.c_(j, i)) return fail("the covariance matrix is not symmetric");
  }
  if (Eigen::LLT<Eigen::MatrixXd> llt(es.c_); llt.info() != Eigen::Success)
    return fail("the covariance matrix is not positive definite");
  if (!read_matrix(es.b_) || !read_vector(es.d_)) return fail("truncated in the eigendecomposition");
  if (!es.b_.allFinite() || !((es.b_.transpose() * es.b_ - Eigen::MatrixXd::Identity(ni, ni)).cwiseAbs().maxCoeff() < 1e-6))
    return fail("the eigenvector matrix is not orthonormal");
  for (int i = 0; i < ni; ++i)
    if (!(std::isfinite(es.d_[i]) && es.d_[i] > 0.0)) return fail("axis length " + std::to_string(i) + " is not finite and > 0");

  const int lambda = p.population_of_restart(ni, es.restart_);
  const Strategy st = strategy(ni, lambda);
  std::uint32_t n_recent = 0;
  if (!r.u32(n_recent)) return fail("truncated before the fitness history");
  if (n_recent > static_cast<std::uint32_t>(st.tol_fun_generations) || n_recent > generation - restart_generation)
    return fail("invalid fitness history length " + std::to_string(n_recent));
  es.recent_best_.resize(n_recent);
  for (double& f : es.recent_best_)
    if (!r.f64(f) || !std::isfinite(f)) return fail("truncated or non-finite in the fitness history");

  std::uint32_t pop = 0;
  if (!r.u32(pop)) return fail("truncated before the population");
  if (pop != static_cast<std::uint32_t>(lambda))
    return fail("population has " + std::to_string(pop) + " individuals, restart " + std::to_string(restart) +
                " has " + std::to_string(lambda));
  if (auto why = read_population(r, pop, es.bounds_, es.population_, es.tally_); !why.empty()) return fail(why);
  if (auto why = read_best(r, generation, static_cast<std::uint32_t>(kCmaesMaxPopulation), es.bounds_, es.tally_);
      !why.empty())
    return fail(why);
  std::uint64_t evals = 0;
  if (!r.u64(evals)) return fail("truncated at the evaluation count");
  if (evals < static_cast<std::uint64_t>(es.tally_.told) || evals > (std::uint64_t{1} << 62))
    return fail("evaluation count " + std::to_string(evals) + " is inconsistent with the population");
  es.tally_.evaluations = static_cast<std::int64_t>(evals);
  if (r.remaining() != 0) return fail(std::to_string(r.remaining()) + " unexpected bytes after the state");
  if ((es.tally_.told > 0 || evals > 0) && !es.tally_.best) return fail("fitness values were told but there is no best individual");
  return es;
}

}  // namespace strider::opt
