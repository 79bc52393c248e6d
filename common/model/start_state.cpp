// Derived values and the initial state of every segment
// (docs/model-format.md, "Starting conditions").
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/model/element_reader.hpp"
#include "common/model/model_draft.hpp"

namespace strider::model_detail {

namespace {

Vec2 rotate(double angle_rad, const Vec2& v) { return Eigen::Rotation2Dd(angle_rad) * v; }

// z x r for an angular velocity w about +z: (-w r_y, w r_x).
Vec2 cross_z(double w, const Vec2& r) { return Vec2(-w * r.y(), w * r.x()); }

std::optional<std::size_t> find_segment(const CompiledModel& m, SegmentRole role, Side side) {
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    if (m.segments[i].role == role && m.segments[i].side == side) return i;
  }
  return std::nullopt;
}

const char* side_word(Side s) { return s == Side::kLeft ? "left" : "right"; }

// A joint's two ends, computed from its parent's and its child's start
// state, may be this fraction of the leg length apart: a simulated state
// carries the constraint solver's small error, a broken one does not.
constexpr double kJointGapFraction = 1e-3;
// A contact may start this many times the static sinking of the whole
// weight on one contact (M g / k) below the ground: a foot in stance sinks
// into the soft contact, a state below the ground does not.
constexpr double kContactSinkFactor = 10.0;

// Puts each entry's state in the slot of its namesake in `named` (the
// segments or the muscles); reports an unknown or repeated name. Returns
// each slot's source line (0: no entry for it).
template <class Named, class Entry, class State>
std::vector<int> place_by_name(ModelDraft& d, const std::vector<Named>& named, const std::vector<Entry>& entries,
                               std::string Entry::*name, const char* attribute, const char* kind,
                               std::vector<State>& slots) {
  std::vector<int> line(named.size(), 0);
  for (const Entry& e : entries) {
    const std::string& n = e.*name;
    std::size_t i = 0;
    while (i < named.size() && named[i].name != n) ++i;
    if (i == named.size()) {
      d.error(e.item, attribute, std::string("names no ") + kind + ": '" + n + "'");
    } else if (line[i] != 0) {
      d.error(e.item, attribute, std::string("second state for ") + kind + " '" + n + "' (first at line " +
                                     std::to_string(line[i]) + ")");
    } else {
      line[i] = e.item.line;
      slots[i] = e.state;
    }
  }
  return line;
}

// Resolves <start_state> by names into model.start_state and the segments'
// initial_* values; reports what is missing, unknown, non-finite or cannot run.
void apply_explicit_start_state(ModelDraft& d) {
  CompiledModel& m = d.model;
  const StartStateDraft& sd = *d.start_state;
  const std::size_t errors_before = d.diagnostics.size();
  StartState state;
  state.phase = sd.phase;
  state.bodies.resize(m.segments.size());
  for (const auto& b : sd.bodies) {
    const BodyStart& s = b.state;
    if (!(s.com_m.allFinite() && std::isfinite(s.angle_rad) && s.velocity_m_s.allFinite() &&
          std::isfinite(s.angular_velocity_rad_s)))
      d.error(b.item, "", "is not finite");
  }
  const std::vector<int> body_line =
      place_by_name(d, m.segments, sd.bodies, &StartStateDraft::Body::segment, "segment", "segment", state.bodies);
  for (std::size_t i = 0; i < m.segments.size(); ++i)
    if (body_line[i] == 0)
      d.error_at(sd.line, "start_state", "", "has no body for segment '" + m.segments[i].name + "'");
  if (!sd.muscles.empty()) {
    state.muscles.resize(m.muscles.size());
    const std::vector<int> muscle_line =
        place_by_name(d, m.muscles, sd.muscles, &StartStateDraft::Muscle::muscle, "name", "muscle", state.muscles);
    for (std::size_t i = 0; i < m.muscles.size(); ++i)
      if (muscle_line[i] == 0)
        d.error_at(sd.line, "start_state", "",
                   "gives muscle states but none for muscle '" + m.muscles[i].name + "' (give all or none)");
  }
  if (d.diagnostics.size() != errors_before) return;

  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    Segment& s = m.segments[i];
    s.initial_com_m = state.bodies[i].com_m;
    s.initial_angle_rad = state.bodies[i].angle_rad;
    s.initial_velocity_m_s = state.bodies[i].velocity_m_s;
    s.initial_angular_velocity_rad_s = state.bodies[i].angular_velocity_rad_s;
  }
  // World position of a point given in segment i's frame.
  auto world = [&](std::size_t i, const Vec2& p) -> Vec2 {
    const Segment& s = m.segments[i];
    return s.initial_com_m + rotate(s.initial_angle_rad, p - s.com_m);
  };
  const double max_gap_m = kJointGapFraction * m.leg_length_m;
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const Joint& jt = m.joints[j];
    const double gap = (world(jt.parent.value, jt.anchor_in_parent_m) - world(jt.child.value, Vec2::Zero())).norm();
    if (!(gap <= max_gap_m))
      d.error_at(sd.line, "start_state", "",
                 "joint '" + jt.name + "' is pulled apart by " + format_number(gap) + " m (more than " +
                     format_number(max_gap_m) + " m, " + format_number(kJointGapFraction) +
                     " of the leg length): the bodies' states do not fit together");
  }
  const double k = m.world.contact_stiffness_n_m;
  const double max_sink_m = kContactSinkFactor * m.total_mass_kg * m.world.gravity_m_s2 / k;
  for (std::size_t c = 0; c < m.contacts.size(); ++c) {
    const double y = world(m.contacts[c].segment.value, m.contacts[c].point_m).y();
    if (!(y >= -max_sink_m))
      d.error(d.contacts[c], "",
              "starts at y = " + format_number(y) + " m in <start_state>, deeper in the ground than " +
                  format_number(max_sink_m) + " m (" + format_number(kContactSinkFactor) + " x M g / k)");
  }
  const double trunk_y = m.segments[m.trunk.value].initial_com_m.y();
  if (trunk_y < m.fall.min_trunk_com_height_m)
    d.error_at(sd.line, "start_state", "",
               "the trunk's centre of mass starts at y = " + format_number(trunk_y) +
                   " m, below min_trunk_com_height_m: the run would start as a fall");
  m.start_state = std::move(state);
}

}  // namespace

void compile_start_state(ModelDraft& d) {
  CompiledModel& m = d.model;
  const std::size_t n = m.segments.size();
  const Side support = m.start.support_side;
  const Side swing = support == Side::kLeft ? Side::kRight : Side::kLeft;

  m.total_mass_kg = 0;
  for (const Segment& s : m.segments) m.total_mass_kg += s.mass_kg;
  const std::size_t support_thigh = *find_segment(m, SegmentRole::kThigh, support);
  const std::size_t support_shank = *find_segment(m, SegmentRole::kShank, support);
  const std::size_t support_foot = *find_segment(m, SegmentRole::kFoot, support);
  m.leg_length_m = m.segments[support_thigh].length_m + m.segments[support_shank].length_m +
                   m.segments[support_foot].length_m;
  m.trunk_speed_m_s = std::sqrt(m.start.froude * m.world.gravity_m_s2 * m.leg_length_m);

  // Forward kinematics, parents before children (the tree is at most
  // segments deep, so n passes always suffice).
  std::vector<Vec2> origin(n, Vec2::Zero());
  std::vector<double> angle(n, 0.0);
  std::vector<bool> placed(n, false);
  angle[m.trunk.value] = m.start.trunk_angle_rad;
  placed[m.trunk.value] = true;
  for (std::size_t pass = 0; pass < n; ++pass) {
    for (const Joint& j : m.joints) {
      const std::size_t p = j.parent.value;
      const std::size_t c = j.child.value;
      if (!placed[p] || placed[c]) continue;
      angle[c] = angle[p] + j.initial_angle_rad;
      origin[c] = origin[p] + rotate(angle[p], j.anchor_in_parent_m);
      placed[c] = true;
    }
  }

  // The support foot's lowest contact sets the ground; the support hip sets x = 0.
  std::optional<double> lowest_y;
  for (const Contact& c : m.contacts) {
    if (c.segment.value != support_foot) continue;
    const double y = (origin[support_foot] + rotate(angle[support_foot], c.point_m)).y();
    if (!lowest_y || y < *lowest_y) lowest_y = y;
  }
  const Vec2 shift(-origin[support_thigh].x(), -*lowest_y);
  for (Vec2& o : origin) o += shift;

  const double v = m.trunk_speed_m_s;
  const std::size_t errors_before = d.diagnostics.size();
  for (const Side side : {support, swing}) {
    const std::size_t thigh = *find_segment(m, SegmentRole::kThigh, side);
    const Vec2 hip = origin[thigh];
    if (!(hip.y() > 0)) {
      d.error_at(d.start_line, "start", "support_side",
                 std::string("the ") + side_word(side) + " hip starts at y = " + format_number(hip.y()) +
                     " m, not above the ground; check the joints' initial angles");
      continue;
    }
    // Rigid rotation about the hip, which moves with the trunk at (v, 0):
    // forward speed v - w (y - y_hip) is 0 (support) or 2v (swing) at y = 0.
    const double w = (side == support ? -v : v) / hip.y();
    for (const SegmentRole role : {SegmentRole::kThigh, SegmentRole::kShank, SegmentRole::kFoot}) {
      Segment& s = m.segments[*find_segment(m, role, side)];
      const std::size_t i = static_cast<std::size_t>(&s - m.segments.data());
      s.initial_angle_rad = angle[i];
      s.initial_com_m = origin[i] + rotate(angle[i], s.com_m);
      s.initial_velocity_m_s = Vec2(v, 0.0) + cross_z(w, s.initial_com_m - hip);
      s.initial_angular_velocity_rad_s = w;
    }
  }
  Segment& trunk = m.segments[m.trunk.value];
  trunk.initial_angle_rad = angle[m.trunk.value];
  trunk.initial_com_m = origin[m.trunk.value] + rotate(angle[m.trunk.value], trunk.com_m);
  trunk.initial_velocity_m_s = Vec2(v, 0.0);
  trunk.initial_angular_velocity_rad_s = 0;
  if (d.diagnostics.size() != errors_before) return;

  // Finite inputs can still overflow (masses of 1e308 add up to inf).
  bool finite = std::isfinite(m.total_mass_kg) && std::isfinite(m.leg_length_m) && std::isfinite(v);
  for (const Segment& s : m.segments) {
    finite = finite && s.initial_com_m.allFinite() && std::isfinite(s.initial_angle_rad) &&
             s.initial_velocity_m_s.allFinite() && std::isfinite(s.initial_angular_velocity_rad_s);
  }
  if (!finite) {
    d.error_at(d.root_line, "strider_model", "",
               "the compiled totals or start state are not finite; check for extreme values");
    return;
  }

  // A start that is already a fall, or has a contact inside the ground, cannot run.
  constexpr double kGroundTolerance_m = 1e-9;
  for (std::size_t i = 0; i < m.contacts.size(); ++i) {
    const Contact& c = m.contacts[i];
    const std::size_t s = c.segment.value;
    const double y = (origin[s] + rotate(angle[s], c.point_m)).y();
    if (y < -kGroundTolerance_m) {
      d.error(d.contacts[i], "",
              "starts below the ground at y = " + format_number(y) +
                  " m (the support foot's lowest contact is at y = 0); check the joints' initial angles");
    }
  }
  if (trunk.initial_com_m.y() < m.fall.min_trunk_com_height_m) {
    d.error_at(d.fall_line, "fall", "min_trunk_com_height_m",
               "the trunk's centre of mass starts at y = " + format_number(trunk.initial_com_m.y()) +
                   " m, below min_trunk_com_height_m: the run would start as a fall");
  }
  // The start pose rules above still check the file's mid-stance pose; an
  // explicit state then replaces what they computed.
  if (d.start_state && d.diagnostics.empty()) apply_explicit_start_state(d);
}

}  // namespace strider::model_detail
