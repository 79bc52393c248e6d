#pragma once
// The open-loop controller the genome encodes (docs/method.md): the gait cycle is
// 10 equal periods; in periods 0-4 muscle m is excited at its own levels
// 0-4, in periods 5-9 at its mirror muscle's levels 0-4 (left/right swap).
// Excitation is piecewise constant; a period boundary belongs to the period
// it starts.
#include <cstddef>
#include <vector>

#include "common/genome/genome_layout.hpp"
#include "common/model/model.hpp"

namespace strider::genome {

class Controller {
 public:
  // Precondition: layout.check(genome) is empty (validated genome).
  Controller(const CompiledModel& model, const Genome& genome);

  double cycle_time_s() const { return cycle_time_s_; }
  // Fraction of a cycle already done at t = 0 (the model's <start_state phase>).
  double start_phase() const { return start_phase_; }
  // Period 0-9 of the cycle at time t >= 0 (s).
  std::size_t period(double t_s) const;
  // Excitation of muscle m in period p (0-9).
  double excitation(std::size_t muscle, std::size_t period) const {
    return table_[period * muscles_ + muscle];
  }
  // Excitation of muscle m at time t (s).
  double excitation_at(std::size_t muscle, double t_s) const {
    return excitation(muscle, period(t_s));
  }

 private:
  double cycle_time_s_ = 0;
  double start_phase_ = 0;
  std::size_t muscles_ = 0;
  std::vector<double> table_;  // [period][muscle], precomputed once
};

}  // namespace strider::genome
