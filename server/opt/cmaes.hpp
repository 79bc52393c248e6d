#pragma once
// CMA-ES (covariance matrix adaptation evolution strategy) with IPOP
// restarts, behind the same ask/tell interface as the GA. It maximises
// fitness. Each generation samples lambda points from a Gaussian
// N(m, sigma^2 C) over the normalised genes (each gene's [lo, hi] -> [0, 1]);
// the mu = lambda / 2 best move the mean, and the evolution paths and the
// rank-one and rank-mu updates adapt C and sigma. Constants and update
// equations are the standard ones of Hansen's tutorial, with positive
// recombination weights only (no active, negative-weight update).
//
// Bounds: a sampled point outside [0, 1] is reflected (or clamped) into the
// box, and that repaired point is what is evaluated and what enters the
// update (its step y = (x - m) / sigma, with the Mahalanobis length of y
// capped at sqrt(n) + 2n / (n + 2) so that a repair never produces a step
// longer than a typical sample). Updating with the evaluated point keeps
// fitness and point consistent, and the new mean, a weighted average of
// points inside the box, never leaves it.
//
// Generation creation (all draws from the one Rng, in this order):
//   1. at the first generation and at each restart: the mean, one uniform
//      draw per gene (unless an initial genome gives the first mean);
//   2. for individual k = 0 .. lambda-1 in order, n standard normals z_k;
//      x_k = m + sigma B D z_k, repaired into the box. With an initial
//      genome, individual 0 of generation 0 is that genome itself (no
//      draws), so a run started from a previous best never loses it.
// The update runs only in advance(), once every fitness is known, and ranks
// by (fitness desc, index asc): the order of tell() calls cannot matter.
//
// Restarts (IPOP): when a stop criterion (CmaesParams) holds after a
// generation's update and restarts remain, the next generation begins a new
// CMA-ES with twice the previous population, a uniform random mean, sigma0
// and C = I. The generation index keeps counting, so the server sees one
// sequence of generations whose size grows at each restart. done() is true
// at max_generations or when a criterion holds with no restart left.
#include <Eigen/Dense>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/core/rng.hpp"
#include "common/objective/gene_bound.hpp"
#include "server/opt/cmaes_params.hpp"
#include "server/opt/generational_optimizer.hpp"

namespace strider::opt {

class Cmaes final : public GenerationalOptimizer {
 public:
  // Validates params, bounds (finite, lo < hi) and initial genomes (right
  // length, inside bounds); only the first initial genome is used (as the
  // first mean and individual 0 of generation 0).
  static Result<Cmaes> create(const CmaesParams& params, std::vector<GeneBound> bounds, std::uint64_t seed,
                              const std::vector<std::vector<double>>& initial = {});
  static Result<Cmaes> restore(std::span<const std::uint8_t> bytes);

  std::string_view kind() const override { return "cmaes"; }
  Result<int> advance() override;
  bool done() const override;
  std::vector<std::uint8_t> save_state() const override;

  const CmaesParams& params() const { return params_; }
  // Restarts begun so far (0 during the first run).
  int restarts() const { return restart_; }
  // The current distribution, in normalised coordinates.
  const Eigen::VectorXd& mean() const { return mean_; }
  double sigma() const { return sigma_; }
  const Eigen::MatrixXd& covariance() const { return c_; }

 private:
  // The distribution after one update, and why the run would stop there.
  struct Update {
    Eigen::VectorXd mean, ps, pc;
    Eigen::MatrixXd c, b;
    Eigen::VectorXd d;
    double sigma = 0.0;
    int decomposed_at = 0;
    std::string stop;  // empty: go on
  };

  Cmaes(CmaesParams params, std::vector<GeneBound> bounds, std::uint64_t seed);
  int genes() const { return static_cast<int>(bounds_.size()); }
  // A fresh distribution: sigma0, C = I, zero paths; the mean at
  // mean_genome, or drawn uniformly in the box without one.
  void begin_restart(int restart, int first_generation, const std::vector<double>* mean_genome);
  void sample_generation(const std::vector<double>* first_genome);
  Update next_distribution() const;
  double normalised(std::size_t gene, double value) const;
  double gene_value(std::size_t gene, double u) const;

  CmaesParams params_;
  int restart_ = 0;
  int restart_generation_ = 0;  // first generation of the current restart
  // Distribution (normalised coordinates). C = B diag(D)^2 B^T as of the
  // last decomposition, made `decomposed_at` updates into this restart.
  Eigen::VectorXd mean_, ps_, pc_, d_;
  Eigen::MatrixXd c_, b_;
  double sigma_ = 0.0;
  int decomposed_at_ = 0;
  std::vector<double> recent_best_;  // best fitness of this restart's last generations (tol_fun)
};

}  // namespace strider::opt
