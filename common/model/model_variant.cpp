#include "common/model/model_variant.hpp"

#include <sstream>

#include <pugixml.hpp>

#include "common/core/exact_number.hpp"
#include "common/model/model_loader.hpp"

namespace strider {
namespace {

// Replaces (or adds) the provenance item describing `what`.
void record(pugi::xml_node root, const std::string& what, const std::string& note) {
  pugi::xml_node prov = root.child("provenance");
  if (!prov) prov = root.prepend_child("provenance");
  for (pugi::xml_node item : prov.children("item")) {
    if (what == item.attribute("what").value()) {
      prov.remove_child(item);
      break;
    }
  }
  pugi::xml_node item = prov.append_child("item");
  item.append_attribute("what") = what.c_str();
  item.append_attribute("status") = "DERIVED";
  item.append_attribute("note") = note.c_str();
}

void set(pugi::xml_node node, const char* name, const std::string& value) {
  pugi::xml_attribute a = node.attribute(name);
  if (!a) a = node.append_attribute(name);
  a = value.c_str();
}

}  // namespace

std::vector<double> robust_start_speed_factors(double e) { return {1.0 - e, 1.0, 1.0 + e}; }

Result<std::string> model_variant_text(const CompiledModel& base, const ModelVariant& v) {
  pugi::xml_document doc;
  const auto parsed = doc.load_buffer(base.text.data(), base.text.size(),
                                      pugi::parse_default | pugi::parse_comments | pugi::parse_declaration);
  if (!parsed) {
    return Result<std::string>::failure(
        Diagnostic{base.source_file, 0, "", "", std::string("base model does not parse: ") + parsed.description()});
  }
  pugi::xml_node root = doc.child("strider_model");
  const std::string from = "run setting (" + v.reason + ") on model " + base.name + " " + base.content_hash;
  if (v.dt_s) {
    set(root.child("world"), "dt_s", exact_number(*v.dt_s));
    record(root, "world dt_s", from + ", whose step is " + exact_number(base.world.dt_s) + " s");
  }
  auto set_list = [&](const char* name, const std::vector<double>& factors, const std::string& meaning) {
    std::string list;
    for (double f : factors) list += (list.empty() ? "" : " ") + exact_number(f);
    pugi::xml_node e = root.child("evaluation");
    if (!e) e = root.insert_child_after("evaluation", root.child("start"));
    set(e, name, list);
    record(root, std::string("evaluation ") + name, from + ": fitness is the worst distance over these " + meaning);
  };
  if (v.start_speed_factors) set_list("start_speed_factors", *v.start_speed_factors, "start speeds");
  if (v.step_factors) set_list("step_factors", *v.step_factors, "fractions of the time step");
  if (v.fall_penalty_fraction) {
    pugi::xml_node e = root.child("evaluation");
    if (!e) e = root.insert_child_after("evaluation", root.child("start"));
    set(e, "fall_penalty_fraction", exact_number(*v.fall_penalty_fraction));
    record(root, "evaluation fall_penalty_fraction",
           from + ": a fall costs this fraction of a whole time limit at the start speed");
  }
  if (v.good_quality_distance_m) {
    pugi::xml_node e = root.child("evaluation");
    if (!e) e = root.insert_child_after("evaluation", root.child("start"));
    set(e, "good_quality_distance_m", exact_number(*v.good_quality_distance_m));
    record(root, "evaluation good_quality_distance_m",
           from + ": a run that stays up is good quality from this distance (m) on; the base model's bar is " +
               exact_number(base.evaluation.good_quality_distance_m) + " m");
  }
  if (v.cycle_time_min_s) {
    set(root.child("genome"), "cycle_time_min_s", exact_number(*v.cycle_time_min_s));
    record(root, "genome cycle_time_min_s", from + ", whose bound is " + exact_number(base.genome.cycle_time_min_s) + " s");
  }
  if (v.cycle_time_max_s) {
    set(root.child("genome"), "cycle_time_max_s", exact_number(*v.cycle_time_max_s));
    record(root, "genome cycle_time_max_s", from + ", whose bound is " + exact_number(base.genome.cycle_time_max_s) + " s");
  }
  if (v.start_state) {
    const StartState& st = *v.start_state;
    if (st.bodies.size() != base.segments.size() || !(st.muscles.empty() || st.muscles.size() == base.muscles.size()))
      return Result<std::string>::failure(Diagnostic{base.source_file, 0, "start_state", "",
                                                       "the start state does not have one entry per segment and muscle"});
    root.remove_child("start_state");
    pugi::xml_node e = root.insert_child_after("start_state", root.child("evaluation") ? root.child("evaluation") : root.child("start"));
    set(e, "phase", exact_number(st.phase));
    if (!v.start_state_note.empty()) set(e, "note", v.start_state_note);
    for (std::size_t i = 0; i < st.bodies.size(); ++i) {
      const BodyStart& b = st.bodies[i];
      pugi::xml_node n = e.append_child("body");
      set(n, "segment", base.segments[i].name);
      set(n, "x_m", exact_number(b.com_m.x()));
      set(n, "y_m", exact_number(b.com_m.y()));
      set(n, "angle_rad", exact_number(b.angle_rad));
      set(n, "vx_m_s", exact_number(b.velocity_m_s.x()));
      set(n, "vy_m_s", exact_number(b.velocity_m_s.y()));
      set(n, "omega_rad_s", exact_number(b.angular_velocity_rad_s));
    }
    for (std::size_t i = 0; i < st.muscles.size(); ++i) {
      const MuscleStart& m = st.muscles[i];
      pugi::xml_node n = e.append_child("muscle");
      set(n, "name", base.muscles[i].name);
      set(n, "ce_length_m", exact_number(m.ce_length_m));
      set(n, "path_velocity_m_s", exact_number(m.path_velocity_m_s));
      if (base.muscles[i].activation_kinetics) set(n, "activation", exact_number(m.activation));
    }
    record(root, "start_state", from + ": " + (v.start_state_note.empty() ? "an explicit start state" : v.start_state_note));
  }
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

Result<CompiledModel> make_model_variant(const CompiledModel& base, const ModelVariant& v) {
  const auto text = model_variant_text(base, v);
  if (!text.ok()) return Result<CompiledModel>(text.errors());
  return load_model_text(text.value(), base.source_file + " (variant: " + v.reason + ")");
}

}  // namespace strider
