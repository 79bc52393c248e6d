#include "common/model/model_loader.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

#include <pugixml.hpp>

#include "common/core/sha256.hpp"
#include "common/model/element_reader.hpp"
#include "common/model/model_draft.hpp"

namespace strider {

namespace {

using model_detail::ElementReader;
using model_detail::ModelDraft;
using model_detail::Need;
using model_detail::Range;
using model_detail::SourceContext;
using model_detail::SourceItem;
using model_detail::SourceLines;

// Model files are a few kilobytes; the cap keeps a hostile input from
// costing unbounded memory.
constexpr std::size_t kMaxModelBytes = std::size_t{64} << 20;
constexpr int kFormatVersion = 1;

std::string labelled(const char* kind, pugi::xml_node node, const char* name_attribute = "name") {
  const std::string name = node.attribute(name_attribute).value();
  if (name.empty()) return kind;
  return std::string(kind) + " '" + name + "'";
}

class Loader {
 public:
  Loader(std::string_view text, std::string file)
      : text_(text), source_{file, text, SourceLines(text), 0} {
    draft_.file = std::move(file);
  }

  Result<CompiledModel> run();

 private:
  void error_at(pugi::xml_node node, std::string element, std::string message) {
    draft_.error_at(source_.line_of(node), std::move(element), "", std::move(message));
  }
  // Elements and text inside `node` that the format does not allow.
  void reject_child(pugi::xml_node child, const std::string& parent_label) {
    if (child.type() == pugi::node_element) {
      error_at(child, parent_label, std::string("unknown element '") + child.name() + "'");
    } else if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
      error_at(child, parent_label, "unexpected text content");
    }
  }
  void reject_children(pugi::xml_node node, const std::string& label) {
    for (const pugi::xml_node child : node.children()) reject_child(child, label);
  }
  // False (and reported) if a singleton element was seen before.
  bool first_of_kind(pugi::xml_node node, int& first_line) {
    if (first_line > 0) {
      error_at(node, "strider_model",
               std::string("duplicate element '") + node.name() + "' (first at line " +
                   std::to_string(first_line) + ")");
      return false;
    }
    first_line = source_.line_of(node);
    return true;
  }
  // Registers a name; reports and returns false if the kind already has it.
  bool unique_name(std::map<std::string, int>& names, const std::optional<std::string>& name,
                   ElementReader& r, const char* kind) {
    if (!name) return false;
    const auto [it, inserted] = names.emplace(*name, r.line());
    if (!inserted) {
      r.error("name", std::string("duplicate ") + kind + " name '" + *name + "' (first defined at line " +
                          std::to_string(it->second) + ")");
    }
    return inserted;
  }
  // The line of every attribute of the element, for later checks' diagnostics.
  static void remember_lines(SourceItem& item, ElementReader& r, pugi::xml_node node) {
    for (const pugi::xml_attribute a : node.attributes())
      item.attribute_lines.emplace_back(a.name(), r.attribute_line(a.name()));
  }

  bool read_root(pugi::xml_node root);
  void read_provenance(pugi::xml_node node);
  void read_world(pugi::xml_node node);
  void read_fall(pugi::xml_node node);
  void read_genome(pugi::xml_node node);
  void read_start(pugi::xml_node node);
  void read_evaluation(pugi::xml_node node);
  void read_start_state(pugi::xml_node node);
  void read_segment(pugi::xml_node node);
  void read_joint(pugi::xml_node node);
  void read_muscle(pugi::xml_node node);
  void read_contact(pugi::xml_node node);
  void resolve_references();
  std::optional<SegmentIndex> resolve(const std::optional<std::string>& name, SourceItem& item,
                                      const char* attribute);

  std::string_view text_;
  SourceContext source_;
  ModelDraft draft_;
  CompiledModel& model_ = draft_.model;

  int provenance_line_ = 0, world_line_ = 0, fall_line_ = 0, genome_line_ = 0, start_line_ = 0,
      evaluation_line_ = 0, start_state_line_ = 0;
  std::map<std::string, int> segment_names_, joint_names_, muscle_names_, contact_names_, item_names_;
  std::map<std::string, SegmentIndex> segment_index_;

  // Segment references, resolved once every segment is known (element order
  // in the file is free).
  struct JointRefs { std::optional<std::string> parent, child; bool anchor_given = false; };
  struct MuscleRefs { std::optional<std::string> origin, insertion, wrap; };
  std::vector<JointRefs> joint_refs_;
  std::vector<MuscleRefs> muscle_refs_;
  std::vector<std::optional<std::string>> contact_refs_;
};

bool Loader::read_root(pugi::xml_node root) {
  ElementReader r(source_, root, "strider_model", draft_.diagnostics);
  draft_.root_line = r.line();
  bool version_ok = false;
  if (const auto version = r.text("format_version", Need::kRequired)) {
    if (*version == std::to_string(kFormatVersion)) {
      version_ok = true;
    } else {
      r.error("format_version", "unsupported format_version '" + *version + "'; this loader reads " +
                                    std::to_string(kFormatVersion));
    }
  }
  model_.name = r.text("name", Need::kRequired).value_or("");
  r.finish();
  return version_ok;
}

void Loader::read_provenance(pugi::xml_node node) {
  ElementReader r(source_, node, "provenance", draft_.diagnostics);
  model_.generated_by = r.text("generated_by", Need::kOptional).value_or("");
  r.finish();
  for (const pugi::xml_node child : node.children()) {
    if (child.type() != pugi::node_element || std::string_view(child.name()) != "item") {
      reject_child(child, "provenance");
      continue;
    }
    ElementReader item(source_, child, labelled("provenance item", child, "what"), draft_.diagnostics);
    ProvenanceItem p;
    const auto what = item.text("what", Need::kRequired);
    if (what) {
      const auto [it, inserted] = item_names_.emplace(*what, item.line());
      if (!inserted) {
        item.error("what", "duplicate provenance item (first at line " + std::to_string(it->second) + ")");
      }
    }
    p.what = what.value_or("");
    p.status = item.choice<std::string>("status", Need::kRequired,
                                        {{"SOURCED", "SOURCED"}, {"DERIVED", "DERIVED"}, {"PLACEHOLDER", "PLACEHOLDER"}})
                   .value_or("");
    p.note = item.text("note", Need::kOptional).value_or("");
    item.finish();
    reject_children(child, item.label());
    model_.provenance.push_back(std::move(p));
  }
}

void Loader::read_world(pugi::xml_node node) {
  ElementReader r(source_, node, "world", draft_.diagnostics);
  WorldSettings& w = model_.world;
  const auto dt = r.number_text("dt_s", Need::kRequired, Range::kPositive);
  w.erp = r.number_or("erp", 0.2, Range::kUnit);
  w.cfm = r.number_or("cfm", 1e-10, Range::kNonNegative);
  w.gravity_m_s2 = r.number_or("gravity_m_s2", 9.81, Range::kNonNegative);
  const auto limit = r.number_text("time_limit_s", Need::kRequired, Range::kPositive);
  w.contact_stiffness_n_m = r.number("contact_stiffness_n_m", Need::kRequired, Range::kPositive).value_or(0);
  w.contact_damping_n_s_m = r.number("contact_damping_n_s_m", Need::kRequired, Range::kNonNegative).value_or(0);
  w.friction = r.number_or("friction", 1.0, Range::kNonNegative);
  if (dt) w.dt_s = dt->value;
  if (limit) w.time_limit_s = limit->value;
  if (dt && limit && dt->value > limit->value) {
    r.error("dt_s", "dt_s (" + dt->text + ") must not exceed time_limit_s (" + limit->text + ")");
  }
  r.finish();
  draft_.world.line = r.line();
  remember_lines(draft_.world, r, node);
  reject_children(node, "world");
}

void Loader::read_fall(pugi::xml_node node) {
  ElementReader r(source_, node, "fall", draft_.diagnostics);
  draft_.fall_line = r.attribute_line("min_trunk_com_height_m");
  model_.fall.min_trunk_com_height_m =
      r.number("min_trunk_com_height_m", Need::kRequired, Range::kNonNegative).value_or(0);
  model_.fall.max_trunk_pitch_rad = r.number("max_trunk_pitch_rad", Need::kRequired, Range::kPositive).value_or(0);
  r.finish();
  reject_children(node, "fall");
}

void Loader::read_genome(pugi::xml_node node) {
  ElementReader r(source_, node, "genome", draft_.diagnostics);
  GenomeBounds& g = model_.genome;
  const auto tmin = r.number_text("cycle_time_min_s", Need::kRequired, Range::kPositive);
  const auto tmax = r.number_text("cycle_time_max_s", Need::kRequired, Range::kPositive);
  if (tmin) g.cycle_time_min_s = tmin->value;
  if (tmax) g.cycle_time_max_s = tmax->value;
  if (tmin && tmax && !(tmin->value < tmax->value)) {
    r.error("cycle_time_min_s",
            "cycle_time_min_s (" + tmin->text + ") must be less than cycle_time_max_s (" + tmax->text + ")");
  }
  const std::size_t errors_before = r.error_count();
  const auto amin = r.number_text("activation_min", Need::kOptional, Range::kUnit);
  const auto amax = r.number_text("activation_max", Need::kOptional, Range::kUnit);
  if (amin) g.activation_min = amin->value;
  if (amax) g.activation_max = amax->value;
  if (!(g.activation_min < g.activation_max) && r.error_count() == errors_before) {
    const std::string lo = amin ? amin->text : model_detail::format_number(g.activation_min);
    const std::string hi = amax ? amax->text : model_detail::format_number(g.activation_max);
    r.error(amin ? "activation_min" : "activation_max",
            "activation_min (" + lo + ") must be less than activation_max (" + hi + ")");
  }
  r.finish();
  draft_.genome.line = r.line();
  remember_lines(draft_.genome, r, node);
  reject_children(node, "genome");
}

// A list of 1..kMaxEvaluationFactors numbers in [lo, hi] (lo open when
// lo_open), separated by spaces; nothing when absent or invalid (reported).
std::optional<std::vector<double>> read_factor_list(ElementReader& r, const char* name, double lo, bool lo_open,
                                                    double hi) {
  const auto list = r.text(name, Need::kOptional);
  if (!list) return std::nullopt;
  std::vector<double> factors;
  std::istringstream in(*list);
  std::string word;
  while (in >> word) {
    double v = 0;
    const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
    if (ec != std::errc() || end != word.data() + word.size() || !std::isfinite(v)) {
      r.error(name, "not a number: '" + word + "'");
      return std::nullopt;
    }
    if (!((lo_open ? v > lo : v >= lo) && v <= hi)) {
      r.error(name, "factor " + word + " is outside " + (lo_open ? "(" : "[") + model_detail::format_number(lo) +
                        ", " + model_detail::format_number(hi) + "]");
      return std::nullopt;
    }
    factors.push_back(v);
  }
  if (factors.empty() || factors.size() > kMaxEvaluationFactors) {
    r.error(name, "needs 1 to " + std::to_string(kMaxEvaluationFactors) + " factors, got " +
                      std::to_string(factors.size()));
    return std::nullopt;
  }
  return factors;
}

void Loader::read_evaluation(pugi::xml_node node) {
  ElementReader r(source_, node, "evaluation", draft_.diagnostics);
  if (auto f = read_factor_list(r, "start_speed_factors", 0.5, false, 2.0)) model_.evaluation.start_speed_factors = *f;
  if (auto f = read_factor_list(r, "step_factors", 0.0, true, 1.0)) model_.evaluation.step_factors = *f;
  model_.evaluation.fall_penalty_fraction = r.number_or("fall_penalty_fraction", 0.0, Range::kNonNegative);
  if (model_.evaluation.fall_penalty_fraction > 10)
    r.error("fall_penalty_fraction", "must be at most 10, got " + model_detail::format_number(model_.evaluation.fall_penalty_fraction));
  model_.evaluation.good_quality_distance_m =
      r.number_or("good_quality_distance_m", kMethodGoodQualityDistanceM, Range::kPositive);
  if (model_.evaluation.good_quality_distance_m > kMaxGoodQualityDistanceM)
    r.error("good_quality_distance_m", "must be at most " + model_detail::format_number(kMaxGoodQualityDistanceM) +
                                           " m, got " + model_detail::format_number(model_.evaluation.good_quality_distance_m));
  r.finish();
  draft_.evaluation.line = r.line();
  remember_lines(draft_.evaluation, r, node);
  reject_children(node, "evaluation");
}

void Loader::read_start(pugi::xml_node node) {
  ElementReader r(source_, node, "start", draft_.diagnostics);
  draft_.start_line = r.line();
  StartConditions& s = model_.start;
  s.froude = r.number_or("froude", 1.5, Range::kNonNegative);
  s.support_side = r.choice<Side>("support_side", Need::kRequired, {{"left", Side::kLeft}, {"right", Side::kRight}})
                       .value_or(Side::kLeft);
  s.trunk_angle_rad = r.number_or("trunk_angle_rad", 0.0);
  r.finish();
  draft_.start.line = r.line();
  remember_lines(draft_.start, r, node);
  reject_children(node, "start");
}

void Loader::read_start_state(pugi::xml_node node) {
  ElementReader r(source_, node, "start_state", draft_.diagnostics);
  model_detail::StartStateDraft d;
  d.line = r.line();
  d.item.line = r.line();
  remember_lines(d.item, r, node);
  d.phase = r.number_or("phase", 0.0, Range::kNonNegative);
  if (!(d.phase < 1)) r.error("phase", "must be in [0, 1) (a fraction of a gait cycle), got " + model_detail::format_number(d.phase));
  r.text("note", Need::kOptional);
  r.finish();
  for (const pugi::xml_node child : node.children()) {
    const std::string_view kind = child.name();
    if (child.type() == pugi::node_element && kind == "body") {
      ElementReader b(source_, child, "body in start_state", draft_.diagnostics);
      model_detail::StartStateDraft::Body body;
      body.item = {b.label(), b.line(), {}, true};
      body.segment = b.text("segment", Need::kRequired).value_or("");
      body.state.com_m = Vec2(b.number("x_m", Need::kRequired).value_or(0), b.number("y_m", Need::kRequired).value_or(0));
      body.state.angle_rad = b.number("angle_rad", Need::kRequired).value_or(0);
      body.state.velocity_m_s =
          Vec2(b.number("vx_m_s", Need::kRequired).value_or(0), b.number("vy_m_s", Need::kRequired).value_or(0));
      body.state.angular_velocity_rad_s = b.number("omega_rad_s", Need::kRequired).value_or(0);
      remember_lines(body.item, b, child);
      b.finish();
      reject_children(child, b.label());
      d.bodies.push_back(std::move(body));
    } else if (child.type() == pugi::node_element && kind == "muscle") {
      ElementReader m(source_, child, "muscle in start_state", draft_.diagnostics);
      model_detail::StartStateDraft::Muscle muscle;
      muscle.item = {m.label(), m.line(), {}, true};
      muscle.muscle = m.text("name", Need::kRequired).value_or("");
      muscle.state.ce_length_m = m.number("ce_length_m", Need::kRequired, Range::kPositive).value_or(0);
      muscle.state.path_velocity_m_s = m.number("path_velocity_m_s", Need::kRequired).value_or(0);
      muscle.state.activation = m.number_or("activation", 0.0, Range::kUnit);
      remember_lines(muscle.item, m, child);
      m.finish();
      reject_children(child, m.label());
      d.muscles.push_back(std::move(muscle));
    } else {
      reject_child(child, "start_state");
    }
  }
  draft_.start_state = std::move(d);
}

void Loader::read_segment(pugi::xml_node node) {
  ElementReader r(source_, node, labelled("segment", node), draft_.diagnostics);
  SourceItem item{r.label(), r.line(), {}, true};
  Segment s;
  const auto name = r.text("name", Need::kRequired);
  item.structure_ok = unique_name(segment_names_, name, r, "segment");
  s.name = name.value_or("");
  const auto role = r.choice<SegmentRole>(
      "role", Need::kRequired,
      {{"trunk", SegmentRole::kTrunk}, {"thigh", SegmentRole::kThigh}, {"shank", SegmentRole::kShank},
       {"foot", SegmentRole::kFoot}});
  const bool has_side = r.has("side");
  const auto side = r.choice<Side>("side", Need::kOptional, {{"left", Side::kLeft}, {"right", Side::kRight}});
  if (!role || (has_side && !side)) item.structure_ok = false;
  if (role) {
    s.role = *role;
    if (*role == SegmentRole::kTrunk && has_side) {
      if (side) r.error("side", "the trunk has no side");
      item.structure_ok = false;
    } else if (*role != SegmentRole::kTrunk && !has_side) {
      r.error("side", "missing required attribute");
      item.structure_ok = false;
    }
  }
  s.side = side.value_or(Side::kNone);
  s.mass_kg = r.number("mass_kg", Need::kRequired, Range::kPositive).value_or(0);
  s.inertia_kg_m2 = r.number("inertia_kg_m2", Need::kRequired, Range::kPositive).value_or(0);
  s.length_m = r.number("length_m", Need::kRequired, Range::kPositive).value_or(0);
  s.com_m.x() = r.number("com_x_m", Need::kRequired).value_or(0);
  s.com_m.y() = r.number("com_y_m", Need::kRequired).value_or(0);
  r.finish();
  reject_children(node, r.label());
  remember_lines(item, r, node);
  if (item.structure_ok) segment_index_.emplace(s.name, SegmentIndex(model_.segments.size()));
  model_.segments.push_back(std::move(s));
  draft_.segments.push_back(std::move(item));
}

void Loader::read_joint(pugi::xml_node node) {
  ElementReader r(source_, node, labelled("joint", node), draft_.diagnostics);
  SourceItem item{r.label(), r.line(), {}, true};
  Joint j;
  JointRefs refs;
  const auto name = r.text("name", Need::kRequired);
  item.structure_ok = unique_name(joint_names_, name, r, "joint");
  j.name = name.value_or("");
  refs.parent = r.text("parent", Need::kRequired);
  refs.child = r.text("child", Need::kRequired);
  const bool has_x = r.has("anchor_x_m");
  const bool has_y = r.has("anchor_y_m");
  if (has_x != has_y) {
    r.error(has_x ? "anchor_y_m" : "anchor_x_m", "give both anchor_x_m and anchor_y_m, or neither");
  }
  refs.anchor_given = has_x && has_y;
  if (has_x) j.anchor_in_parent_m.x() = r.number("anchor_x_m", Need::kRequired).value_or(0);
  if (has_y) j.anchor_in_parent_m.y() = r.number("anchor_y_m", Need::kRequired).value_or(0);
  // The simulator measures a joint angle within half a turn of its range's
  // centre, so a range must be narrower than a full turn; limits beyond
  // two turns are certainly a units mistake (degrees for radians).
  const auto limit = [&](const char* attribute) -> std::optional<model_detail::NumberText> {
    auto v = r.number_text(attribute, Need::kRequired);
    if (v && std::abs(v->value) > 2 * std::numbers::pi) {
      r.error(attribute, "must be within [-2 pi, 2 pi] (radians), got '" + v->text + "'");
      return std::nullopt;
    }
    return v;
  };
  const auto lo = limit("lo_rad");
  const auto hi = limit("hi_rad");
  const auto initial = r.number_text("initial_angle_rad", Need::kRequired);
  if (lo) j.lo_rad = lo->value;
  if (hi) j.hi_rad = hi->value;
  if (initial) j.initial_angle_rad = initial->value;
  if (lo && hi && !(lo->value < hi->value)) {
    r.error("lo_rad", "lo_rad (" + lo->text + ") must be less than hi_rad (" + hi->text + ")");
  } else if (lo && hi && !(hi->value - lo->value < 2 * std::numbers::pi)) {
    r.error("hi_rad", "the range [lo_rad, hi_rad] = [" + lo->text + ", " + hi->text +
                          "] must be narrower than a full turn (2 pi)");
  } else if (lo && hi && initial && (initial->value < lo->value || initial->value > hi->value)) {
    r.error("initial_angle_rad", "initial_angle_rad (" + initial->text + ") is outside [lo_rad, hi_rad] = [" +
                                     lo->text + ", " + hi->text + "]");
  }
  r.finish();
  reject_children(node, r.label());
  remember_lines(item, r, node);
  model_.joints.push_back(std::move(j));
  joint_refs_.push_back(std::move(refs));
  draft_.joints.push_back(std::move(item));
}

void Loader::read_muscle(pugi::xml_node node) {
  ElementReader r(source_, node, labelled("muscle", node), draft_.diagnostics);
  SourceItem item{r.label(), r.line(), {}, true};
  Muscle m;
  MuscleRefs refs;
  const auto name = r.text("name", Need::kRequired);
  item.structure_ok = unique_name(muscle_names_, name, r, "muscle");
  m.name = name.value_or("");
  const auto group = r.text("group", Need::kRequired);
  const auto side = r.choice<Side>("side", Need::kRequired, {{"left", Side::kLeft}, {"right", Side::kRight}});
  if (!group || !side) item.structure_ok = false;
  m.group = group.value_or("");
  m.side = side.value_or(Side::kNone);
  refs.origin = r.text("origin_segment", Need::kRequired);
  m.origin.point_m.x() = r.number("origin_x_m", Need::kRequired).value_or(0);
  m.origin.point_m.y() = r.number("origin_y_m", Need::kRequired).value_or(0);
  refs.insertion = r.text("insertion_segment", Need::kRequired);
  m.insertion.point_m.x() = r.number("insertion_x_m", Need::kRequired).value_or(0);
  m.insertion.point_m.y() = r.number("insertion_y_m", Need::kRequired).value_or(0);

  const bool has_f = r.has("fmax_n");
  const bool has_pcsa = r.has("pcsa_m2");
  const bool has_stress = r.has("stress_pa");
  if (has_f && (has_pcsa || has_stress)) {
    r.error("fmax_n", "give fmax_n or pcsa_m2 with stress_pa, not both");
  } else if (has_f) {
    m.fmax_n = r.number("fmax_n", Need::kRequired, Range::kPositive).value_or(0);
  } else if (has_pcsa || has_stress) {
    const auto pcsa = r.number("pcsa_m2", Need::kRequired, Range::kPositive);
    const auto stress = r.number("stress_pa", Need::kRequired, Range::kPositive);
    if (pcsa && stress) {
      m.fmax_n = *pcsa * *stress;
      if (!std::isfinite(m.fmax_n)) r.error("pcsa_m2", "pcsa_m2 x stress_pa is not finite");
    }
  } else {
    r.error("fmax_n", "missing required attribute (or give pcsa_m2 with stress_pa)");
  }
  m.fibre_length_m = r.number("fibre_length_m", Need::kRequired, Range::kPositive).value_or(0);
  m.tendon_length_m = r.number("tendon_length_m", Need::kRequired, Range::kPositive).value_or(0);
  m.vmax_fibre_lengths_per_s = r.number("vmax_fibre_lengths_per_s", Need::kRequired, Range::kPositive).value_or(0);
  m.serial_strain_at_fmax = r.number("serial_strain_at_fmax", Need::kRequired, Range::kPositive).value_or(0);
  m.parallel_strain_at_fmax = r.number("parallel_strain_at_fmax", Need::kRequired, Range::kPositive).value_or(0);
  m.curvature_k = r.number_or("curvature_k", 0.17, Range::kPositive);
  m.activation_kinetics = r.boolean("activation_kinetics", Need::kOptional).value_or(false);
  r.finish();
  remember_lines(item, r, node);

  SourceItem wrap_item{"", 0, {}, true};
  for (const pugi::xml_node child : node.children()) {
    if (child.type() != pugi::node_element || std::string_view(child.name()) != "wrap") {
      reject_child(child, r.label());
      continue;
    }
    if (!wrap_item.label.empty()) {
      error_at(child, r.label(),
               "duplicate element 'wrap' (first at line " + std::to_string(wrap_item.line) + ")");
      continue;
    }
    ElementReader w(source_, child, "wrap in " + r.label(), draft_.diagnostics);
    wrap_item = SourceItem{w.label(), w.line(), {}, true};
    WrapCylinder cyl;
    refs.wrap = w.text("segment", Need::kRequired);
    if (!refs.wrap) wrap_item.structure_ok = false;
    cyl.centre_m.x() = w.number("centre_x_m", Need::kRequired).value_or(0);
    cyl.centre_m.y() = w.number("centre_y_m", Need::kRequired).value_or(0);
    cyl.radius_m = w.number("radius_m", Need::kRequired, Range::kPositive).value_or(0);
    cyl.direction = w.choice<int>("direction", Need::kRequired, {{"ccw", +1}, {"cw", -1}}).value_or(+1);
    w.finish();
    reject_children(child, w.label());
    remember_lines(wrap_item, w, child);
    m.wrap = cyl;
  }
  model_.muscles.push_back(std::move(m));
  muscle_refs_.push_back(std::move(refs));
  draft_.muscles.push_back(std::move(item));
  draft_.wraps.push_back(std::move(wrap_item));
}

void Loader::read_contact(pugi::xml_node node) {
  ElementReader r(source_, node, labelled("contact", node), draft_.diagnostics);
  SourceItem item{r.label(), r.line(), {}, true};
  Contact c;
  const auto name = r.text("name", Need::kRequired);
  item.structure_ok = unique_name(contact_names_, name, r, "contact");
  c.name = name.value_or("");
  contact_refs_.push_back(r.text("segment", Need::kRequired));
  c.point_m.x() = r.number("x_m", Need::kRequired).value_or(0);
  c.point_m.y() = r.number("y_m", Need::kRequired).value_or(0);
  r.finish();
  reject_children(node, r.label());
  remember_lines(item, r, node);
  model_.contacts.push_back(std::move(c));
  draft_.contacts.push_back(std::move(item));
}

std::optional<SegmentIndex> Loader::resolve(const std::optional<std::string>& name, SourceItem& item,
                                            const char* attribute) {
  if (!name) {
    item.structure_ok = false;
    return std::nullopt;
  }
  const auto it = segment_index_.find(*name);
  if (it != segment_index_.end()) return it->second;
  if (segment_names_.count(*name) == 0) draft_.error(item, attribute, "undefined segment '" + *name + "'");
  // else: the segment exists but is itself in error; that is reported there.
  item.structure_ok = false;
  return std::nullopt;
}

void Loader::resolve_references() {
  for (std::size_t i = 0; i < model_.joints.size(); ++i) {
    Joint& j = model_.joints[i];
    SourceItem& item = draft_.joints[i];
    const auto parent = resolve(joint_refs_[i].parent, item, "parent");
    const auto child = resolve(joint_refs_[i].child, item, "child");
    if (parent) j.parent = *parent;
    if (child) j.child = *child;
    if (parent && !joint_refs_[i].anchor_given) {
      j.anchor_in_parent_m = Vec2(model_.segments[parent->value].length_m, 0.0);
    }
  }
  for (std::size_t i = 0; i < model_.muscles.size(); ++i) {
    Muscle& m = model_.muscles[i];
    if (const auto s = resolve(muscle_refs_[i].origin, draft_.muscles[i], "origin_segment")) m.origin.segment = *s;
    if (const auto s = resolve(muscle_refs_[i].insertion, draft_.muscles[i], "insertion_segment")) {
      m.insertion.segment = *s;
    }
    if (m.wrap) {
      if (const auto s = resolve(muscle_refs_[i].wrap, draft_.wraps[i], "segment")) m.wrap->segment = *s;
    }
  }
  for (std::size_t i = 0; i < model_.contacts.size(); ++i) {
    if (const auto s = resolve(contact_refs_[i], draft_.contacts[i], "segment")) model_.contacts[i].segment = *s;
  }
}

Result<CompiledModel> Loader::run() {
  if (text_.size() > kMaxModelBytes) {
    return Result<CompiledModel>::failure(
        Diagnostic{draft_.file, 0, "", "", "model text is larger than 64 MiB"});
  }
  // pugixml would stop at a NUL byte; XML does not allow one anyway.
  if (const auto nul = text_.find('\0'); nul != std::string_view::npos) {
    return Result<CompiledModel>::failure(
        Diagnostic{draft_.file, source_.lines.line_at(nul), "", "", "malformed XML: NUL byte in the text"});
  }
  const std::string_view bom = "\xEF\xBB\xBF";
  source_.base_offset = text_.substr(0, bom.size()) == bom ? bom.size() : 0;
  pugi::xml_document doc;
  const std::string_view body = text_.substr(source_.base_offset);
  const pugi::xml_parse_result parsed =
      doc.load_buffer(body.data(), body.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    const std::size_t offset = source_.base_offset + static_cast<std::size_t>(std::max<std::ptrdiff_t>(parsed.offset, 0));
    return Result<CompiledModel>::failure(Diagnostic{draft_.file, source_.lines.line_at(offset), "", "",
                                                     std::string("malformed XML: ") + parsed.description()});
  }
  pugi::xml_node root;
  for (const pugi::xml_node top : doc.children()) {
    if (top.type() == pugi::node_element) {
      if (!root) {
        root = top;
      } else {
        error_at(top, top.name(), "more than one root element");
      }
    } else if (top.type() == pugi::node_pcdata || top.type() == pugi::node_cdata) {
      error_at(top, "", "text outside the root element");
    }
  }
  if (!root) {
    draft_.error_at(1, "", "", "malformed XML: no root element");
    return Result<CompiledModel>(std::move(draft_.diagnostics));
  }
  if (std::string_view(root.name()) != "strider_model") {
    error_at(root, root.name(), "root element must be 'strider_model'");
    return Result<CompiledModel>(std::move(draft_.diagnostics));
  }
  // Another format version may mean anything: read nothing more.
  if (!read_root(root)) return Result<CompiledModel>(std::move(draft_.diagnostics));

  for (const pugi::xml_node child : root.children()) {
    if (child.type() != pugi::node_element) {
      reject_child(child, "strider_model");
      continue;
    }
    const std::string_view kind = child.name();
    if (kind == "provenance") {
      if (first_of_kind(child, provenance_line_)) read_provenance(child);
    } else if (kind == "world") {
      if (first_of_kind(child, world_line_)) read_world(child);
    } else if (kind == "fall") {
      if (first_of_kind(child, fall_line_)) read_fall(child);
    } else if (kind == "genome") {
      if (first_of_kind(child, genome_line_)) read_genome(child);
    } else if (kind == "start") {
      if (first_of_kind(child, start_line_)) read_start(child);
    } else if (kind == "evaluation") {
      if (first_of_kind(child, evaluation_line_)) read_evaluation(child);
    } else if (kind == "start_state") {
      if (first_of_kind(child, start_state_line_)) read_start_state(child);
    } else if (kind == "segment") {
      read_segment(child);
    } else if (kind == "joint") {
      read_joint(child);
    } else if (kind == "muscle") {
      read_muscle(child);
    } else if (kind == "contact") {
      read_contact(child);
    } else {
      reject_child(child, "strider_model");
    }
  }
  const std::pair<const char*, int> singletons[] = {
      {"world", world_line_}, {"fall", fall_line_}, {"genome", genome_line_}, {"start", start_line_}};
  for (const auto& [kind, line] : singletons) {
    if (line == 0) {
      draft_.error_at(draft_.root_line, "strider_model", "",
                      std::string("missing required element '") + kind + "'");
    }
  }
  resolve_references();
  check_structure(draft_);
  if (draft_.diagnostics.empty()) compile_start_state(draft_);
  if (draft_.diagnostics.empty()) check_plausibility(draft_);
  if (!draft_.diagnostics.empty()) return Result<CompiledModel>(std::move(draft_.diagnostics));

  model_.source_file = draft_.file;
  model_.text = std::string(text_);
  model_.content_hash = sha256_hex(text_);
  return Result<CompiledModel>(std::move(model_));
}

}  // namespace

Result<CompiledModel> load_model_text(std::string_view xml_text, std::string source_name) {
  // Any allocation failure is the only exception pugixml or the loader can
  // raise; report it rather than let it escape into a server.
  const std::string file = source_name;
  try {
    Loader loader(xml_text, std::move(source_name));
    return loader.run();
  } catch (const std::bad_alloc&) {
    return Result<CompiledModel>::failure(Diagnostic{file, 0, "", "", "out of memory while loading the model"});
  }
}

Result<CompiledModel> load_model_file(const std::string& path) {
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) {
    return Result<CompiledModel>::failure(Diagnostic{
        path, 0, "", "", "cannot open model file: " + std::generic_category().message(errno)});
  }
  std::string bytes;
  char buffer[65536];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, file.get());
    bytes.append(buffer, n);
    if (bytes.size() > kMaxModelBytes) {
      return Result<CompiledModel>::failure(Diagnostic{path, 0, "", "", "model file is larger than 64 MiB"});
    }
    if (n < sizeof buffer) break;
  }
  if (std::ferror(file.get())) {
    return Result<CompiledModel>::failure(Diagnostic{
        path, 0, "", "", "cannot read model file: " + std::generic_category().message(errno)});
  }
  return load_model_text(bytes, path);
}

}  // namespace strider
