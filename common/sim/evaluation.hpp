#pragma once
// One fitness evaluation: build a SimWorld, drive it with the genome's
// controller for the model's time limit, stop at the first fall (unless
// early termination is off) and derive the gait metrics.
//
// Fitness = x_end - x_start of the trunk's centre of mass (docs/physics.md
// sections 5.4/5.5: a fall ends the run, no penalty). A fall is, checked after each
// step: trunk centre of mass below fall.min_trunk_com_height_m; trunk
// rotated more than fall.max_trunk_pitch_rad from its start angle; an end of
// the trunk, a thigh or a shank below y = 0; a NaN/inf state; an ODE
// solver message.
//
// With <evaluation fall_penalty_fraction f>, a run that fell scores its
// distance minus f x (start trunk speed) x (time limit).
//
// Divergence (docs/model-format.md "Plausibility guard"): a NaN/inf state,
// or bodies holding more energy than the start state plus everything the
// muscles could have supplied, always ends the run. Such a run is marked
// diverged and scores min(0, distance at the last plausible step): a
// numerical blow-up is never rewarded.
//
// A model with <start_state phase> starts the controller that far into its
// cycle; whole cycles are then counted from the first cycle boundary.
//
// Robustness: the model's <evaluation start_speed_factors step_factors>
// (default {1} and {1}) run the genome once per combination, every start
// velocity scaled by the speed factor and the step by the step factor; the
// fitness is the worst distance and the reported metrics are that run's.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "common/genome/genome_layout.hpp"
#include "common/model/model.hpp"

namespace strider::sim {

struct EvaluationOptions {
  double dt_s = 0;                 // 0: the model's time step
  bool early_termination = true;   // false: always simulate the whole time limit
  bool muscles_enabled = true;     // false: bare chain (benchmark, tests)
  double time_limit_s = 0;         // 0: the model's time limit
  double kinematics_interval_s = 0;  // > 0: record a frame this often and at the end
  // > 0: capture the whole state at the step nearest the end of this whole
  // cycle (EvaluationResult::captured), as gait morphing's next start.
  std::size_t capture_at_cycle = 0;
  // Empty: the model's evaluation settings. Otherwise these.
  std::vector<double> start_speed_factors;
  std::vector<double> step_factors;  // of dt_s (or the model's step)
};

// One row of the stick-figure trajectory; values are in the order of
// KinematicsTrace::columns (x, y pairs).
struct KinematicsFrame {
  double time_s = 0;
  std::vector<double> values;
};

struct KinematicsTrace {
  std::vector<std::string> columns;  // "hip_left_x", "hip_left_y", ...
  std::vector<KinematicsFrame> frames;
};

struct EvaluationResult {
  double fitness = 0;        // m
  bool fell = false;
  double fall_time_s = 0;    // time of the first fall (valid if fell)
  std::string fall_reason;   // empty unless fell
  bool diverged = false;     // non-finite or implausible state; fitness min(0, last plausible distance)
  std::string diverged_reason;  // empty unless diverged
  double distance_m = 0;     // trunk com x_end - x_start (= fitness)
  double duration_s = 0;     // simulated time
  double speed_m_s = 0;      // mean forward speed over whole cycles
  std::size_t whole_cycles = 0;
  double cycle_time_s = 0;
  double stride_length_m = 0;  // speed x cycle time
  double leg_length_m = 0;     // h
  double relative_stride = 0;  // l / h
  double froude = 0;           // u^2 / (g h)
  double duty_factor = 0;      // over whole cycles, mean of both feet
  double metabolic_energy_j = 0;
  double mechanical_energy_j = 0;
  // Metabolic energy per kilogram of body mass and metre of forward travel
  // over the whole run (its start included); 0 if the trunk did not move
  // forward.
  double cost_of_transport_j_kg_m = 0;
  std::size_t steps = 0;
  double max_out_of_plane_m = 0;  // largest |z| of any body during the run
  double max_tilt_rad = 0;        // largest tilt of any body's z axis
  // Largest (body energy gained) / (energy bound) over the run; the guard
  // fires above 1. Healthy gaits stay far below.
  double energy_guard_ratio = 0;
  double start_speed_factor = 1;  // of the reported (worst) run
  double dt_s = 0;                // step of the reported (worst) run
  std::size_t runs = 1;           // simulations behind this result
  KinematicsTrace kinematics;     // empty unless requested
  // With capture_at_cycle: the state there, its phase the controller's at
  // that step; empty if the run ended (fell, diverged, time limit) first.
  std::optional<StartState> captured;
  double captured_time_s = 0;
};

// Validates the genome against the model's layout (diagnostics name the
// gene) and runs the simulation. Deterministic: the same model, genome and
// options give bit-identical results in every thread.
Result<EvaluationResult> evaluate(const CompiledModel& model, const genome::Genome& genome,
                                  const EvaluationOptions& options = {},
                                  const std::string& genome_source = "<genome>");

// The kinematics trace as CSV: header "time_s,<columns>" then one row per
// frame, numbers printed so that they read back exactly.
std::string kinematics_csv(const KinematicsTrace& trace);

}  // namespace strider::sim
