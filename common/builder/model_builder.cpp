#include "common/builder/model_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>

#include "common/builder/cone_inertia.hpp"
#include "common/builder/leg_pose.hpp"
#include "common/builder/muscle_placement.hpp"
#include "common/builder/number_text.hpp"

namespace strider::builder {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const char* const kJoints[3] = {"hip", "knee", "ankle"};
const char* const kSegments[3] = {"thigh", "shank", "foot"};

std::vector<std::string> make_known_names() {
  std::vector<std::string> n = {
      "body_mass_kg", "leg_length_m", "trunk_angle_deg",
      "thigh_fraction_of_leg_length", "tib_mt_over_femur", "femur_length_m",
      "shank_fraction_of_leg_length", "tibia_fraction_of_tib_mt",
      "thigh_mass_fraction", "shank_mass_fraction", "foot_mass_fraction",
      "thigh_com_fraction", "shank_com_fraction", "foot_com_fraction",
      "trunk_length_per_leg_length", "trunk_com_fraction", "hip_position_fraction",
      "segment_density_kg_m3",
      "knee_included_angle_deg", "ankle_included_angle_deg",
      "swing_passive_torque_fraction",
      "joint_limit_deg", "knee_hyperextension_limit_deg",
      "extensor_mass_percent_hip", "extensor_mass_percent_knee", "extensor_mass_percent_ankle",
      "flexor_share",
      "hip_range_deg", "knee_range_deg", "ankle_range_deg",
      "knee_extensor_wrap_angle_deg", "ankle_extensor_wrap_angle_deg",
      "muscle_density_kg_m3", "muscle_stress_pa", "vmax_fibre_lengths_per_s",
      "serial_strain_at_fmax", "parallel_strain_at_fmax", "curvature_k", "activation_kinetics",
      "dt_s", "erp", "cfm", "gravity_m_s2", "friction",
      "contact_deflection_per_leg_length", "contact_damping_ratio", "time_limit_s",
      "fall_min_trunk_com_height_per_leg_length", "fall_max_trunk_pitch_deg",
      "froude",
      "cycle_time_min_s_reference", "cycle_time_max_s_reference",
      "cycle_time_reference_leg_length_m"};
  // Flexors have no inputs of their own: each is a copy of its joint's
  // extensor (docs/method.md: "the same properties", 59% of the mass).
  for (const char* j : kJoints) {
    const std::string m = std::string(j) + "_extensor";
    n.push_back(m + "_moment_arm_per_leg_length");
    n.push_back(m + "_fibre_length_per_leg_length");
    n.push_back(m + "_tendon_per_fibre");
  }
  return n;
}

// The command for the header comment: "--" may not appear in an XML
// comment, so options are listed by name (the exact command is in
// <provenance generated_by>).
std::string comment_command(const std::string& command) {
  std::istringstream in(command);
  std::string token, base, overrides;
  bool in_override = false;
  while (in >> token) {
    if (token.rfind("--", 0) == 0) {
      overrides += (overrides.empty() ? "" : ", ") + token.substr(2);
      in_override = true;
    } else if (in_override) {
      overrides += " " + token;
      in_override = false;
    } else {
      base += (base.empty() ? "" : " ") + token;
    }
  }
  return "`" + base + "`" + (overrides.empty() ? "" : " with overrides " + overrides);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Reads values with range checks, collecting every problem.
class Reader {
 public:
  Reader(const std::vector<SpeciesValue>& values, std::string file) : file_(std::move(file)) {
    for (const auto& v : values) values_[v.name] = v;
  }
  bool has(const std::string& n) const { return values_.count(n) != 0; }
  // lo < value < hi (open) unless the inclusive flags say otherwise.
  double get(const std::string& n, double lo, double hi, bool lo_inclusive = false,
             bool hi_inclusive = false) {
    const auto it = values_.find(n);
    if (it == values_.end()) {
      errors_.push_back({file_, 0, "species", n, "required value is missing"});
      return std::nan("");
    }
    const double v = it->second.value;
    const bool lo_ok = lo_inclusive ? v >= lo : v > lo;
    const bool hi_ok = hi_inclusive ? v <= hi : v < hi;
    if (!lo_ok || !hi_ok) {
      errors_.push_back({file_, it->second.line, "value '" + n + "'", "value",
                         exact_text(v) + " is outside " + (lo_inclusive ? "[" : "(") + exact_text(lo) +
                             ", " + exact_text(hi) + (hi_inclusive ? "]" : ")")});
    }
    return v;
  }
  void error(const std::string& n, const std::string& message) {
    const auto it = values_.find(n);
    errors_.push_back({file_, it == values_.end() ? 0 : it->second.line,
                       it == values_.end() ? std::string("species") : "value '" + n + "'", "", message});
  }
  Diagnostics& errors() { return errors_; }

 private:
  std::string file_;
  std::map<std::string, SpeciesValue> values_;
  Diagnostics errors_;
};

struct MuscleSpec {
  std::string group;     // e.g. "knee_extensor"
  int joint = 0;         // 0 hip, 1 knee, 2 ankle
  bool extensor = true;
  int required_sign = +1;  // sign of dL/dq
  bool wrapped = false;
  double mass_kg = 0, moment_arm_m = 0, fibre_m = 0, tendon_m = 0, fmax_n = 0, pcsa_m2 = 0;
  double wrap_angle_rad = 0;
  PlacedMuscle placed;
};

}  // namespace

const std::vector<OverrideName>& override_names() {
  static const std::vector<OverrideName> names = {
      {"extensor-mass-percent", &BuildOverrides::extensor_mass_percent, "extensor mass per joint, % body mass (all joints)"},
      {"vmax", &BuildOverrides::vmax_fibre_lengths_per_s, "maximum contraction velocity, fibre lengths/s"},
      {"stress-pa", &BuildOverrides::stress_pa, "maximum isometric stress, Pa"},
      {"flexor-share", &BuildOverrides::flexor_share, "flexor mass / extensor mass"},
  };
  return names;
}

const std::vector<std::string>& known_value_names() {
  static const std::vector<std::string> names = make_known_names();
  return names;
}

Result<BuiltModel> build_model(const SpeciesInput& input, const BuildOptions& options) {
  // --- overrides replace input values (recorded as PLACEHOLDER) ---
  std::vector<SpeciesValue> values = input.values;
  auto override_value = [&](const std::string& n, double v, const std::string& flag) {
    for (auto& e : values) {
      if (e.name != n) continue;
      e.note = "command-line override " + flag + " " + exact_text(v) + " for sensitivity work (input value " +
               exact_text(e.value) + " " + e.status + ": " + e.note + ")";
      e.status = "PLACEHOLDER";
      e.value = v;
      return;
    }
    values.push_back({n, v, "PLACEHOLDER", "command-line override " + flag + " " + exact_text(v), 0});
  };
  const BuildOverrides& ov = options.overrides;
  if (ov.extensor_mass_percent) {
    for (const char* j : kJoints) {
      override_value(std::string("extensor_mass_percent_") + j, *ov.extensor_mass_percent, "--extensor-mass-percent");
    }
  }
  if (ov.vmax_fibre_lengths_per_s) override_value("vmax_fibre_lengths_per_s", *ov.vmax_fibre_lengths_per_s, "--vmax");
  if (ov.stress_pa) override_value("muscle_stress_pa", *ov.stress_pa, "--stress-pa");
  if (ov.flexor_share) override_value("flexor_share", *ov.flexor_share, "--flexor-share");

  Reader r(values, input.source_file);
  const auto& known = known_value_names();
  for (const auto& v : values) {
    if (std::find(known.begin(), known.end(), v.name) == known.end()) {
      r.errors().push_back({input.source_file, v.line, "value '" + v.name + "'", "name",
                            "unknown value name (see docs/species-format.md)"});
    }
  }

  // --- body and segment lengths (leg length exact by construction) ---
  const double mass = r.get("body_mass_kg", 0, 1e6);
  const double h = r.get("leg_length_m", 0, 100);
  const double trunk_angle = r.get("trunk_angle_deg", -90, 90, true, true) * kDeg;
  double thigh_len = std::nan("");
  const int thigh_rules = r.has("thigh_fraction_of_leg_length") + r.has("tib_mt_over_femur") + r.has("femur_length_m");
  if (thigh_rules != 1) {
    r.error("thigh_fraction_of_leg_length",
            "give exactly one of thigh_fraction_of_leg_length, tib_mt_over_femur, femur_length_m");
  } else if (r.has("thigh_fraction_of_leg_length")) {
    thigh_len = r.get("thigh_fraction_of_leg_length", 0, 1) * h;
  } else if (r.has("tib_mt_over_femur")) {
    thigh_len = h / (1.0 + r.get("tib_mt_over_femur", 0, 100));
  } else {
    thigh_len = r.get("femur_length_m", 0, h);
  }
  double shank_len = std::nan("");
  const int shank_rules = r.has("shank_fraction_of_leg_length") + r.has("tibia_fraction_of_tib_mt");
  if (shank_rules != 1) {
    r.error("shank_fraction_of_leg_length",
            "give exactly one of shank_fraction_of_leg_length, tibia_fraction_of_tib_mt");
  } else if (r.has("shank_fraction_of_leg_length")) {
    shank_len = r.get("shank_fraction_of_leg_length", 0, 1) * h;
  } else {
    shank_len = r.get("tibia_fraction_of_tib_mt", 0, 1) * (h - thigh_len);
  }
  const double foot_len = h - thigh_len - shank_len;
  if (!(foot_len > 0)) r.error("leg_length_m", "thigh + shank leave no length for the foot");
  const std::array<double, 3> seg_len{thigh_len, shank_len, foot_len};

  // --- masses: legs from fractions, trunk the rest (total exact) ---
  std::array<double, 3> seg_mass{}, seg_com{};
  for (int i = 0; i < 3; ++i) {
    seg_mass[i] = mass * r.get(std::string(kSegments[i]) + "_mass_fraction", 0, 0.5);
    seg_com[i] = r.get(std::string(kSegments[i]) + "_com_fraction", 0.25, 0.75, true, true);
  }
  const double trunk_mass = mass - 2.0 * (seg_mass[0] + seg_mass[1] + seg_mass[2]);
  if (!(trunk_mass > 0)) r.error("thigh_mass_fraction", "leg masses leave no mass for the trunk");
  const double trunk_len = r.get("trunk_length_per_leg_length", 0, 20) * h;
  const double trunk_com = r.get("trunk_com_fraction", 0.25, 0.75);
  const double hip_pos = r.get("hip_position_fraction", 0, 1, true, true);
  const double density = r.get("segment_density_kg_m3", 0, 1e5);

  // --- pose ---
  const double knee_incl = r.get("knee_included_angle_deg", 0, 180);
  const double ankle_incl = r.get("ankle_included_angle_deg", 0, 180);
  const double swing_fraction = r.get("swing_passive_torque_fraction", 0, 1, false, true);
  const double limit = r.get("joint_limit_deg", 90, 180) * kDeg;
  // Optional: where a knee is known to lock straight (ligaments, not
  // muscles, stop a human knee a few degrees past straight).
  const bool knee_locks = r.has("knee_hyperextension_limit_deg");
  const double knee_hyperextension_limit =
      knee_locks ? r.get("knee_hyperextension_limit_deg", 0, 90, true, true) * kDeg : 0.0;

  // --- muscles ---
  const double flexor_share = r.get("flexor_share", 0, 10);
  const double muscle_density = r.get("muscle_density_kg_m3", 0, 1e5);
  const double stress = r.get("muscle_stress_pa", 0, 1e8);
  const double vmax = r.get("vmax_fibre_lengths_per_s", 0, 1e3);
  const double serial = r.get("serial_strain_at_fmax", 0, 10);
  const double parallel = r.get("parallel_strain_at_fmax", 0, 10);
  const double curvature = r.get("curvature_k", 0, 100);
  const double kinetics = r.get("activation_kinetics", 0, 1, true, true);
  if (kinetics != 0 && kinetics != 1) r.error("activation_kinetics", "must be 0 or 1");

  std::vector<MuscleSpec> muscles;
  for (int j = 0; j < 3; ++j) {
    MuscleSpec ext;
    ext.joint = j;
    ext.extensor = true;
    ext.group = std::string(kJoints[j]) + "_extensor";
    // Extension: hip and ankle joint angle decreases, knee increases.
    ext.required_sign = (j == 1) ? -1 : +1;
    ext.wrapped = j > 0;
    ext.mass_kg = mass * r.get(std::string("extensor_mass_percent_") + kJoints[j], 0, 100) / 100.0;
    ext.moment_arm_m = r.get(ext.group + "_moment_arm_per_leg_length", 0, 1) * h;
    if (r.has(ext.group + "_fibre_length_per_leg_length")) {
      ext.fibre_m = r.get(ext.group + "_fibre_length_per_leg_length", 0, 1) * h;
    } else {
      // Sellers' rule: fibre length = MTU excursion over the joint range,
      // which with a constant moment arm is moment arm x range.
      ext.fibre_m = ext.moment_arm_m * r.get(std::string(kJoints[j]) + "_range_deg", 0, 360) * kDeg;
    }
    ext.tendon_m = ext.fibre_m * r.get(ext.group + "_tendon_per_fibre", 0, 100);
    if (ext.wrapped) ext.wrap_angle_rad = r.get(ext.group + "_wrap_angle_deg", 0, 180) * kDeg;
    ext.pcsa_m2 = ext.mass_kg / muscle_density / ext.fibre_m;
    ext.fmax_n = stress * ext.pcsa_m2;
    // The flexor is the extensor's copy (fibre, tendon, moment arm, wrap
    // angle) on the flexion side with flexor_share of its mass. At the knee
    // and ankle it wraps too, so its moment arm cannot shrink or reverse as
    // the joint extends: it is the muscle that stops hyperextension.
    MuscleSpec flex = ext;
    flex.extensor = false;
    flex.group = std::string(kJoints[j]) + "_flexor";
    flex.required_sign = -ext.required_sign;
    flex.mass_kg = ext.mass_kg * flexor_share;
    flex.pcsa_m2 = flex.mass_kg / muscle_density / flex.fibre_m;
    flex.fmax_n = stress * flex.pcsa_m2;
    muscles.push_back(ext);
    muscles.push_back(flex);
  }

  // --- world, fall, genome, start ---
  const double dt = r.get("dt_s", 0, 1);
  const double erp = r.get("erp", 0, 1, false, true);
  const double cfm = r.get("cfm", 0, 1, true, false);
  const double gravity = r.get("gravity_m_s2", 0, 100, true, false);
  const double friction = r.get("friction", 0, 100, true, false);
  const double deflection = r.get("contact_deflection_per_leg_length", 0, 1);
  const double damping_ratio = r.get("contact_damping_ratio", 0, 100, true, false);
  const double time_limit = r.get("time_limit_s", 0, 1000);
  const double fall_height = r.get("fall_min_trunk_com_height_per_leg_length", 0, 2, true, false) * h;
  const double fall_pitch = r.get("fall_max_trunk_pitch_deg", 0, 180) * kDeg;
  const double froude = r.get("froude", 0, 100);
  const double ct_min_ref = r.get("cycle_time_min_s_reference", 0, 100);
  const double ct_max_ref = r.get("cycle_time_max_s_reference", 0, 100);
  const double ct_ref_leg = r.get("cycle_time_reference_leg_length_m", 0, 100);
  if (!r.errors().empty()) return r.errors();
  if (!(ct_min_ref < ct_max_ref)) r.error("cycle_time_min_s_reference", "must be below cycle_time_max_s_reference");

  // --- inertia ---
  std::array<double, 3> seg_inertia{};
  for (int i = 0; i < 3; ++i) {
    const auto f = limb_frustum(seg_mass[i], seg_len[i], seg_com[i], density);
    seg_inertia[i] = f ? f->inertia_kg_m2 : std::nan("");
  }
  const auto trunk_cone = trunk_double_cone(trunk_mass, trunk_len, trunk_com, density);
  if (!trunk_cone) r.error("trunk_com_fraction", "outside the range two cones can have");

  // --- swing pose: every joint flexed from the support angles until the
  // stretched extensor's passive torque is swing_fraction of what the
  // flexor holds at full activation (docs/species-format.md "Swing pose").
  // Flexing by t stretches the extensor by r t (constant moment arm r), its
  // tendon and parallel element in series (CE off): passive torque
  // r^2 t Fe / (serial s_se + parallel s_pe); the flexor copy holds Ff r.
  std::array<double, 3> swing_flexion{};
  for (int j = 0; j < 3; ++j) {
    const MuscleSpec& e = muscles[2 * j];
    const MuscleSpec& f = muscles[2 * j + 1];
    swing_flexion[j] = swing_fraction * (f.fmax_n / e.fmax_n) * (serial * e.tendon_m + parallel * e.fibre_m) /
                       e.moment_arm_m;
  }

  // --- mid-stance pose ---
  PoseBody body;
  body.trunk_angle_rad = trunk_angle;
  body.trunk_mass_kg = trunk_mass;
  body.trunk_com_from_hip_m = (trunk_com - hip_pos) * trunk_len * Vec2(std::cos(trunk_angle), std::sin(trunk_angle));
  body.length_m = seg_len;
  body.com_fraction = seg_com;
  body.mass_kg = seg_mass;
  const double knee_q = -(std::numbers::pi - knee_incl * kDeg);
  const double ankle_q = std::numbers::pi - ankle_incl * kDeg;
  const auto stance =
      solve_mid_stance(body, knee_q, ankle_q, SwingFlexion{swing_flexion[0], swing_flexion[1], swing_flexion[2]});
  if (!stance) {
    r.error("knee_included_angle_deg", "no hip angle puts the toe below the centre of mass at mid-stance");
    return r.errors();
  }
  if (stance->swing_clearance_m < 0.05 * h) {
    r.error("swing_passive_torque_fraction", "swing leg clears the ground by " + trig_text(stance->swing_clearance_m) +
                                          " m, less than 5% of leg length");
  }
  // Joint limits: +-joint_limit_deg about the support leg's mid-stance angle,
  // clipped to +-3.14 rad, inside the hinge range [-pi, pi] after printing
  // (extreme on purpose: the muscles limit motion, docs/method.md); the knee's
  // extension side at knee_hyperextension_limit_deg past straight when given.
  const double pi = 3.14;
  const std::array<double, 3> limit_centre{stance->support.hip_rad, stance->support.knee_rad,
                                           stance->support.ankle_rad};
  std::array<double, 3> limit_lo{}, limit_hi{};
  const std::array<double, 3> swing_q{stance->swing.hip_rad, stance->swing.knee_rad, stance->swing.ankle_rad};
  for (int j = 0; j < 3; ++j) {
    limit_lo[j] = std::max(limit_centre[j] - limit, -pi);
    limit_hi[j] = std::min(limit_centre[j] + limit, pi);
    if (j == 1 && knee_locks) limit_hi[j] = std::min(limit_hi[j], knee_hyperextension_limit);
    if (!(swing_q[j] > limit_lo[j] + 0.1 && swing_q[j] < limit_hi[j] - 0.1)) {
      r.error("joint_limit_deg", std::string("the swing ") + kJoints[j] +
                                     " start angle is within 0.1 rad of its joint limit");
    }
  }
  if (!r.errors().empty()) return r.errors();

  // --- muscle attachments in the support leg's mid-stance pose ---
  const Vec2 hip_world = Vec2::Zero();
  const LegPoints leg = pose_leg(body, stance->support, hip_world);
  const Vec2 trunk_dir(std::cos(trunk_angle), std::sin(trunk_angle));
  const Vec2 trunk_origin = hip_world - hip_pos * trunk_len * trunk_dir;
  auto unit = [](double a) { return Vec2(std::cos(a), std::sin(a)); };
  std::array<JointPose, 3> joint_pose;
  // Hip muscles run along the trunk axis: the extensor from the trunk's rear
  // part, the flexor from its front part; when the hip is at an end of the
  // trunk (an upright human trunk) both come from the trunk's side.
  joint_pose[0] = {leg.hip, trunk_origin, trunk_angle, leg.segment_angle_rad[0], trunk_dir,
                   unit(leg.segment_angle_rad[0])};
  joint_pose[1] = {leg.knee, leg.hip, leg.segment_angle_rad[0], leg.segment_angle_rad[1],
                   -unit(leg.segment_angle_rad[0]), unit(leg.segment_angle_rad[1])};
  joint_pose[2] = {leg.ankle, leg.knee, leg.segment_angle_rad[1], leg.segment_angle_rad[2],
                   -unit(leg.segment_angle_rad[1]), unit(leg.segment_angle_rad[2])};
  const std::array<double, 3> parent_share{0.5, seg_len[0] / (seg_len[0] + seg_len[1]),
                                           seg_len[1] / (seg_len[1] + seg_len[2])};
  for (auto& m : muscles) {
    const double rest = m.fibre_m + m.tendon_m;
    JointPose pose = joint_pose[m.joint];
    if (m.joint == 0) {
      const bool from_rear = m.extensor ? hip_pos > 0 : !(hip_pos < 1);
      pose.toward_parent = from_rear ? Vec2(-trunk_dir) : Vec2(trunk_dir);
    }
    const auto placed = m.wrapped ? place_wrapped(pose, rest, m.moment_arm_m, m.wrap_angle_rad,
                                                  m.required_sign, parent_share[m.joint])
                                  : place_straight(pose, rest, m.moment_arm_m, m.required_sign);
    if (!placed) {
      r.error(std::string(kJoints[m.joint]) + "_extensor_tendon_per_fibre",
              m.group + ": rest length " + exact_text(rest) + " m is too short for its wrap (moment arm x wrap angle)");
      continue;
    }
    m.placed = *placed;
  }
  if (!r.errors().empty()) return r.errors();

  // --- cycle time bounds by dynamic similarity: T ~ sqrt(h / g) ---
  const double ct_scale = std::sqrt(h / ct_ref_leg);
  const double contact_k = mass * gravity / (deflection * h);
  const double contact_c = 2.0 * damping_ratio * std::sqrt(contact_k * mass);

  // --- provenance counts ---
  BuiltModel out;
  ModelSummary& s = out.summary;
  s.name = input.name;
  s.taxon = input.taxon;
  s.body_mass_kg = mass;
  s.leg_length_m = h;
  s.segment_length_m = seg_len;
  s.trunk_length_m = trunk_len;
  for (int j = 0; j < 3; ++j) {
    s.fmax_n[j] = muscles[2 * j].fmax_n;
    s.fmax_n[3 + j] = muscles[2 * j + 1].fmax_n;
  }
  for (const auto& v : values) {
    if (v.status == "SOURCED") ++s.sourced;
    else if (v.status == "DERIVED") ++s.derived;
    else ++s.placeholder;
  }

  // --- XML ---
  using E = std::string;
  auto X = exact_text;
  auto T = trig_text;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<!-- Generated by " << xml_escape(comment_command(options.command)) << " (strider_builder, format 1) from the species\n"
    << "     input " << xml_escape(input.source_file) << "; do not edit: change the input and regenerate\n"
    << "     (models/README.md). Inputs: " << s.sourced << " SOURCED, " << s.derived << " DERIVED, "
    << s.placeholder << " PLACEHOLDER;\n"
    << "     every input value and its provenance is listed in <provenance>. Results from a model\n"
    << "     with PLACEHOLDER values are not reproductions of Sellers & Manning 2007. -->\n";
  x << "<strider_model format_version=\"1\" name=\"" << xml_escape(input.name) << "\">\n";
  x << "  <provenance generated_by=\"" << xml_escape(options.command) << " (strider_builder format 1)\">\n";
  for (const auto& v : values) {
    x << "    <item what=\"input " << xml_escape(v.name) << " = " << X(v.value) << "\" status=\"" << v.status
      << "\" note=\"" << xml_escape(v.note) << "\"/>\n";
  }
  x << "  </provenance>\n";
  x << "  <!-- " << xml_escape(input.taxon) << ": body mass " << X(mass) << " kg, leg length " << X(h)
    << " m; contact k = m g / (deflection h), c = 2 zeta sqrt(k m);\n"
    << "       cycle time bounds = reference x sqrt(h / " << X(ct_ref_leg) << " m). -->\n";
  x << "  <world dt_s=\"" << X(dt) << "\" erp=\"" << X(erp) << "\" cfm=\"" << X(cfm) << "\" gravity_m_s2=\""
    << X(gravity) << "\" time_limit_s=\"" << X(time_limit) << "\"\n"
    << "         contact_stiffness_n_m=\"" << X(contact_k) << "\" contact_damping_n_s_m=\"" << X(contact_c)
    << "\" friction=\"" << X(friction) << "\"/>\n";
  x << "  <fall min_trunk_com_height_m=\"" << X(fall_height) << "\" max_trunk_pitch_rad=\"" << X(fall_pitch)
    << "\"/>\n";
  x << "  <genome cycle_time_min_s=\"" << X(ct_min_ref * ct_scale) << "\" cycle_time_max_s=\""
    << X(ct_max_ref * ct_scale) << "\" activation_min=\"0\" activation_max=\"1\"/>\n";
  x << "  <start froude=\"" << X(froude) << "\" support_side=\"left\" trunk_angle_rad=\"" << X(trunk_angle)
    << "\"/>\n";
  x << "  <!-- trunk: two cones base to base, rear cone " << X(trunk_cone->rear_length_m) << " m, base radius "
    << X(trunk_cone->base_radius_m) << " m; limbs: frusta; density " << X(density) << " kg/m^3 -->\n";
  x << "  <segment name=\"trunk\" role=\"trunk\" mass_kg=\"" << X(trunk_mass) << "\" inertia_kg_m2=\""
    << X(trunk_cone->inertia_kg_m2) << "\" length_m=\"" << X(trunk_len) << "\" com_x_m=\""
    << X(trunk_com * trunk_len) << "\" com_y_m=\"0\"/>\n";
  const char* const sides[2] = {"left", "right"};
  for (const char* side : sides) {
    for (int i = 0; i < 3; ++i) {
      x << "  <segment name=\"" << kSegments[i] << "_" << side << "\" role=\"" << kSegments[i] << "\" side=\""
        << side << "\" mass_kg=\"" << X(seg_mass[i]) << "\" inertia_kg_m2=\"" << X(seg_inertia[i])
        << "\" length_m=\"" << X(seg_len[i]) << "\" com_x_m=\"" << X(seg_com[i] * seg_len[i])
        << "\" com_y_m=\"0\"/>\n";
    }
  }
  for (int k = 0; k < 2; ++k) {
    const std::string side = sides[k];
    const LegAngles& a = k == 0 ? stance->support : stance->swing;
    const std::array<double, 3> q{a.hip_rad, a.knee_rad, a.ankle_rad};
    const std::array<E, 3> parent{"trunk", "thigh_" + side, "shank_" + side};
    const std::array<double, 3> anchor{hip_pos * trunk_len, seg_len[0], seg_len[1]};
    if (k == 0) {
      x << "  <!-- " << side << " leg: support, mid-stance pose -->\n";
    } else {
      char flexion[128];
      std::snprintf(flexion, sizeof flexion, "hip %.2f, knee %.2f, ankle %.2f deg", swing_flexion[0] / kDeg,
                    swing_flexion[1] / kDeg, swing_flexion[2] / kDeg);
      x << "  <!-- " << side << " leg: swing pose = support angles + flexion " << flexion << ", where\n"
        << "       each extensor's passive torque is " << X(swing_fraction)
        << " of what its flexor holds at full activation -->\n";
    }
    for (int j = 0; j < 3; ++j) {
      x << "  <joint name=\"" << kJoints[j] << "_" << side << "\" parent=\"" << parent[j] << "\" child=\""
        << kSegments[j] << "_" << side << "\" anchor_x_m=\"" << X(anchor[j]) << "\" anchor_y_m=\"0\" lo_rad=\""
        << T(limit_lo[j]) << "\" hi_rad=\"" << T(limit_hi[j]) << "\" initial_angle_rad=\""
        << T(q[j]) << "\"/>\n";
    }
  }
  for (const char* side_c : sides) {
    const std::string side = side_c;
    for (const auto& m : muscles) {
      const std::string parent = m.joint == 0 ? "trunk" : std::string(kSegments[m.joint - 1]) + "_" + side;
      const std::string child = std::string(kSegments[m.joint]) + "_" + side;
      if (side == "left") {
        x << "  <!-- " << m.group << ": mass " << X(m.mass_kg) << " kg, PCSA " << X(m.pcsa_m2)
          << " m^2, moment arm " << X(m.moment_arm_m) << " m, rest length " << X(m.fibre_m + m.tendon_m)
          << " m -->\n";
      }
      x << "  <muscle name=\"" << m.group << "_" << side << "\" group=\"" << m.group << "\" side=\"" << side
        << "\"\n"
        << "          origin_segment=\"" << parent << "\" origin_x_m=\"" << T(m.placed.origin_local_m.x())
        << "\" origin_y_m=\"" << T(m.placed.origin_local_m.y()) << "\"\n"
        << "          insertion_segment=\"" << child << "\" insertion_x_m=\""
        << T(m.placed.insertion_local_m.x()) << "\" insertion_y_m=\"" << T(m.placed.insertion_local_m.y())
        << "\"\n"
        << "          fmax_n=\"" << X(m.fmax_n) << "\" fibre_length_m=\"" << X(m.fibre_m) << "\" tendon_length_m=\""
        << X(m.tendon_m) << "\"\n"
        << "          vmax_fibre_lengths_per_s=\"" << X(vmax) << "\" serial_strain_at_fmax=\"" << X(serial)
        << "\" parallel_strain_at_fmax=\"" << X(parallel) << "\"\n"
        << "          curvature_k=\"" << X(curvature) << "\" activation_kinetics=\""
        << (kinetics != 0 ? "true" : "false") << "\"";
      if (m.placed.wrapped) {
        x << ">\n    <wrap segment=\"" << child << "\" centre_x_m=\"0\" centre_y_m=\"0\" radius_m=\""
          << X(m.placed.wrap_radius_m) << "\" direction=\"" << (m.placed.direction > 0 ? "ccw" : "cw")
          << "\"/>\n  </muscle>\n";
      } else {
        x << "/>\n";
      }
    }
  }
  for (const char* side : sides) {
    x << "  <contact name=\"toe_" << side << "\" segment=\"foot_" << side << "\" x_m=\"" << X(foot_len)
      << "\" y_m=\"0\"/>\n";
  }
  x << "</strider_model>\n";
  out.xml_text = x.str();
  return out;
}

}  // namespace strider::builder
