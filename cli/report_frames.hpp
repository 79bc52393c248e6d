#pragma once
// Stick-figure frames from a re-simulated gait's kinematics trace (every
// step recorded): one whole cycle for Figure 1, and evenly spaced frames of
// the whole run for the animation. The figure points are fixed by name,
// so every species' frames have the same columns.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "common/core/result.hpp"
#include "common/model/model.hpp"
#include "common/sim/evaluation.hpp"

namespace strider::cli {

// Joint centres and toes of both legs, then the trunk's ends and centre of
// mass (the trunk_rear end is the trunk frame's origin).
inline const std::vector<std::string>& figure_points() {
  static const std::vector<std::string> p{"hip_left",  "knee_left",  "ankle_left",  "toe_left",
                                          "hip_right", "knee_right", "ankle_right", "toe_right",
                                          "trunk_front", "trunk_com", "trunk_rear"};
  return p;
}

// "hip_left_x,hip_left_y,...".
inline std::string figure_points_header() {
  std::string s;
  for (const auto& p : figure_points()) s += (s.empty() ? "" : ",") + p + "_x," + p + "_y";
  return s;
}

struct StickFrame {
  double time_s = 0;
  std::vector<double> xy;  // x, y per figure point
};

// Each figure point's x column in the trace, or an error naming the missing one.
inline Result<std::vector<std::size_t>> figure_point_columns(const sim::KinematicsTrace& trace) {
  std::vector<std::size_t> cols;
  for (const auto& p : figure_points()) {
    const auto it = std::find(trace.columns.begin(), trace.columns.end(), p + "_x");
    if (it == trace.columns.end() || it + 1 == trace.columns.end() || *(it + 1) != p + "_y")
      return Result<std::vector<std::size_t>>::failure(
          Diagnostic{"kinematics", 0, "", "", "the trace has no point '" + p + "'"});
    cols.push_back(static_cast<std::size_t>(it - trace.columns.begin()));
  }
  return cols;
}

inline StickFrame stick_frame(const sim::KinematicsFrame& f, const std::vector<std::size_t>& cols) {
  StickFrame s;
  s.time_s = f.time_s;
  for (const std::size_t c : cols) {
    s.xy.push_back(f.values[c]);
    s.xy.push_back(f.values[c + 1]);
  }
  return s;
}

// The trace's frame nearest time t (frames in time order).
inline std::size_t nearest_frame(const sim::KinematicsTrace& trace, double t_s) {
  const auto it = std::lower_bound(trace.frames.begin(), trace.frames.end(), t_s,
                                   [](const sim::KinematicsFrame& f, double t) { return f.time_s < t; });
  std::size_t i = static_cast<std::size_t>(it - trace.frames.begin());
  if (i >= trace.frames.size()) return trace.frames.size() - 1;
  if (i > 0 && t_s - trace.frames[i - 1].time_s <= trace.frames[i].time_s - t_s) --i;
  return i;
}

// The start of the run's last whole cycle: cycle boundaries lie at
// (k - phase0) x cycle time (the controller's, common/genome/controller.cpp),
// a run started part-way into a cycle counting from its first boundary.
// Nothing if the run holds no whole cycle.
inline std::optional<double> last_whole_cycle_start_s(const CompiledModel& model, const sim::EvaluationResult& run) {
  const double cycle = run.cycle_time_s;
  const double phase0 = model.start_state ? model.start_state->phase : 0.0;
  if (!(cycle > 0)) return std::nullopt;
  // Allow one step's rounding at the end of the run.
  const double end_s = run.duration_s + 0.5 * run.dt_s;
  std::optional<double> start;
  for (int k = phase0 > 0 ? 1 : 0;; ++k) {
    const double from = (k - phase0) * cycle;
    if (from + cycle > end_s) break;
    start = from;
  }
  return start;
}

// n frames of the last whole cycle, evenly spaced in time from its start
// (the cycle's end, the same pose one stride on, is left out).
inline Result<std::vector<StickFrame>> cycle_frames(const CompiledModel& model, const sim::EvaluationResult& run,
                                                    int n) {
  const auto cols = figure_point_columns(run.kinematics);
  if (!cols.ok()) return Result<std::vector<StickFrame>>(cols.errors());
  const auto start = last_whole_cycle_start_s(model, run);
  if (!start || run.kinematics.frames.empty())
    return Result<std::vector<StickFrame>>::failure(Diagnostic{"kinematics", 0, "", "", "the run holds no whole cycle"});
  std::vector<StickFrame> out;
  for (int i = 0; i < n; ++i) {
    const double t = *start + run.cycle_time_s * i / n;
    out.push_back(stick_frame(run.kinematics.frames[nearest_frame(run.kinematics, t)], cols.value()));
  }
  return out;
}

// Animation frames every interval_s from the start to the end of the run,
// each with the trunk's mean forward speed over the cycle before it (since
// the start within the first cycle; none at t = 0).
struct AnimationFrame {
  StickFrame frame;
  std::optional<double> speed_m_s;
};

inline Result<std::vector<AnimationFrame>> animation_frames(const sim::EvaluationResult& run, double interval_s) {
  const auto cols = figure_point_columns(run.kinematics);
  if (!cols.ok()) return Result<std::vector<AnimationFrame>>(cols.errors());
  const sim::KinematicsTrace& trace = run.kinematics;
  const std::size_t com = cols.value()[9];  // trunk_com
  std::vector<AnimationFrame> out;
  if (trace.frames.empty()) return out;
  const double end_s = trace.frames.back().time_s;
  for (int k = 0;; ++k) {
    const double t = interval_s * k;
    if (t > end_s + 0.5 * run.dt_s) break;
    const std::size_t i = nearest_frame(trace, t);
    const std::size_t back = nearest_frame(trace, std::max(0.0, trace.frames[i].time_s - run.cycle_time_s));
    AnimationFrame a;
    a.frame = stick_frame(trace.frames[i], cols.value());
    const double dt = trace.frames[i].time_s - trace.frames[back].time_s;
    if (dt > 0) a.speed_m_s = (trace.frames[i].values[com] - trace.frames[back].values[com]) / dt;
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace strider::cli
