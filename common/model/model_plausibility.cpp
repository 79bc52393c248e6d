// Physical plausibility of a compiled model (docs/model-format.md
// "Plausibility limits"): values that are each valid but together describe
// no animal the simulator can run — a step that would take for ever, a mass
// the constraint solver cannot balance against its neighbours, a muscle
// stronger than the whole body could be, a start faster than any gait.
#include <algorithm>
#include <cmath>
#include <string>

#include "common/model/element_reader.hpp"
#include "common/model/model_draft.hpp"
#include "common/model/plausibility_limits.hpp"

namespace strider::model_detail {

namespace {

using namespace strider::limits;

const char* const kSee = " (docs/model-format.md \"Plausibility limits\")";

class Checker {
 public:
  explicit Checker(ModelDraft& d) : d_(d) {}

  // Reports `what` = v unless lo <= v <= hi (a NaN is never inside).
  void within(const SourceItem& item, std::string_view attribute, const std::string& what, double v, double lo,
              double hi, const std::string& because = "") {
    if (v >= lo && v <= hi) return;
    const std::string bound = v >= lo ? "above the maximum " + format_number(hi) : "below the minimum " + format_number(lo);
    d_.error(item, attribute,
             "implausible: " + what + " is " + format_number(v) + ", " + bound + (because.empty() ? "" : "; " + because) +
                 kSee);
  }
  // A point (segment frame) of segment s at most kMaxPointReach lengths from its midpoint.
  void reach(const SourceItem& item, std::string_view attribute, const char* what, std::size_t s, const Vec2& p) {
    const Segment& seg = d_.model.segments[s];
    const double reach = (p - Vec2(0.5 * seg.length_m, 0)).norm() / seg.length_m;
    within(item, attribute, std::string(what) + "'s distance from the midpoint of segment '" + seg.name +
                                "', in its lengths,", reach, 0, kMaxPointReach,
           "a point of a body lies on or near it");
  }

 private:
  ModelDraft& d_;
};

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

}  // namespace

void check_plausibility(ModelDraft& d) {
  const CompiledModel& m = d.model;
  Checker c(d);
  const double M = m.total_mass_kg, h = m.leg_length_m, g0 = kStandardGravity_m_s2;
  const WorldSettings& w = m.world;

  // Time: the step count bounds an evaluation's cost; a step above 10 ms
  // cannot resolve the muscles' 80 ms activation dynamics or an impact.
  double steps = 0;
  for (const double f : m.evaluation.step_factors) steps += w.time_limit_s / (w.dt_s * f);
  steps *= static_cast<double>(m.evaluation.start_speed_factors.size());
  c.within(d.world, "dt_s",
           "the number of steps per evaluation (time_limit_s / dt_s, summed over the step factors, times the start "
           "speeds)",
           steps, 0, kMaxStepsPerEvaluation, "an evaluation would not end in reasonable time");
  c.within(d.world, "dt_s", "the step (s)", w.dt_s, 0, kMaxStep_s);
  c.within(d.world, "time_limit_s", "the time limit (s)", w.time_limit_s, 0, kMaxTimeLimit_s,
           "a run is a few seconds; check the unit");
  c.within(d.world, "gravity_m_s2", "gravity (m/s^2)", w.gravity_m_s2, 0, kMaxGravity_m_s2);

  // Size: absolute scale, then everything relative to M and h.
  const SourceItem root{"strider_model", d.root_line, {}, true};
  c.within(root, "", "the total mass (kg)", M, kMinTotalMass_kg, kMaxTotalMass_kg);
  c.within(root, "",
           "the total mass over the cube of the leg length (kg/m^3)", M / (h * h * h), kMinBulk_kg_m3,
           kMaxBulk_kg_m3, "no body is that sparse or denser than lead filling the cube");
  for (std::size_t i = 0; i < m.segments.size(); ++i) {
    const Segment& s = m.segments[i];
    const SourceItem& item = d.segments[i];
    c.within(item, "mass_kg", "the segment's share of the total mass", s.mass_kg / M, kMinSegmentMassFraction, 1,
             "the joint solver cannot balance masses that far apart");
    c.within(item, "inertia_kg_m2", "inertia / (mass_kg x length_m^2)",
             s.inertia_kg_m2 / (s.mass_kg * s.length_m * s.length_m), kMinInertiaRatio, kMaxInertiaRatio,
             "between a sphere of a tenth of the length and a ring of radius length_m");
    c.within(item, "length_m", "length_m / leg length", s.length_m / h, kMinSegmentLengthRatio,
             kMaxSegmentLengthRatio);
    c.reach(item, "com_x_m", "the centre of mass", i, s.com_m);
  }
  for (std::size_t j = 0; j < m.joints.size(); ++j)
    c.reach(d.joints[j], "anchor_x_m", "the anchor", m.joints[j].parent.value, m.joints[j].anchor_in_parent_m);
  for (std::size_t i = 0; i < m.contacts.size(); ++i)
    c.reach(d.contacts[i], "x_m", "the contact", m.contacts[i].segment.value, m.contacts[i].point_m);

  for (std::size_t i = 0; i < m.muscles.size(); ++i) {
    const Muscle& mu = m.muscles[i];
    const SourceItem& item = d.muscles[i];
    const bool fmax_given = std::any_of(item.attribute_lines.begin(), item.attribute_lines.end(),
                                        [](const auto& a) -> bool { return a.first == "fmax_n"; });
    const char* force = fmax_given ? "fmax_n" : "pcsa_m2";
    c.within(item, force, "fmax x fibre_length_m / total mass (J/kg)", mu.fmax_n * mu.fibre_length_m / M, 0,
             kMaxMuscleStress_pa / kMuscleDensity_kg_m3,
             "stronger than a muscle as heavy as the whole body at 1 MPa (fmax is " +
                 format_number(mu.fmax_n / (M * g0)) + " x the body weight)");
    c.within(item, "fibre_length_m", "fibre_length_m / leg length", mu.fibre_length_m / h, kMinMuscleLengthRatio,
             kMaxMuscleLengthRatio);
    c.within(item, "tendon_length_m", "tendon_length_m / leg length", mu.tendon_length_m / h,
             kMinMuscleLengthRatio, kMaxMuscleLengthRatio);
    c.within(item, "vmax_fibre_lengths_per_s", "vmax (fibre lengths/s)", mu.vmax_fibre_lengths_per_s,
             kMinVmax_per_s, kMaxVmax_per_s);
    c.within(item, "serial_strain_at_fmax", "the tendon strain at fmax", mu.serial_strain_at_fmax,
             kMinStrainAtFmax, kMaxStrainAtFmax);
    c.within(item, "parallel_strain_at_fmax", "the parallel element's strain at fmax", mu.parallel_strain_at_fmax,
             kMinStrainAtFmax, kMaxStrainAtFmax);
    c.within(item, "curvature_k", "curvature_k", mu.curvature_k, kMinCurvatureK, kMaxCurvatureK);
    c.reach(item, "origin_x_m", "the origin", mu.origin.segment.value, mu.origin.point_m);
    c.reach(item, "insertion_x_m", "the insertion", mu.insertion.segment.value, mu.insertion.point_m);
    if (mu.wrap) {
      c.within(d.wraps[i], "radius_m", "radius_m / leg length", mu.wrap->radius_m / h, kMinWrapRadiusRatio,
               kMaxWrapRadiusRatio);
      c.reach(d.wraps[i], "centre_x_m", "the cylinder", mu.wrap->segment.value, mu.wrap->centre_m);
    }
  }

  // Ground contact, scaled by the weight on it.
  c.within(d.world, "contact_stiffness_n_m", "contact stiffness x leg length / (total mass x g0)",
           w.contact_stiffness_n_m * h / (M * g0), kMinContactStiffnessRatio, kMaxContactStiffnessRatio,
           "the weight would sink the contact by more than a tenth of the leg or less than 1e-6 of it");
  c.within(d.world, "contact_damping_n_s_m", "the contact damping ratio c / (2 sqrt(k M))",
           w.contact_damping_n_s_m / (2 * std::sqrt(w.contact_stiffness_n_m * M)), 0, kMaxContactDampingRatio);
  c.within(d.world, "friction", "friction", w.friction, 0, kMaxFriction);

  // Start: the energy the run starts with, at its fastest start speed.
  c.within(d.start, "froude", "froude", m.start.froude, 0, kMaxStartFroude);
  double kinetic = 0;
  for (const Segment& s : m.segments)
    kinetic += 0.5 * s.mass_kg * s.initial_velocity_m_s.squaredNorm() +
               0.5 * s.inertia_kg_m2 * s.initial_angular_velocity_rad_s * s.initial_angular_velocity_rad_s;
  const double fastest = max_of(m.evaluation.start_speed_factors);
  kinetic *= fastest * fastest;
  const bool explicit_state = d.start_state.has_value();
  c.within(explicit_state ? d.start_state->item : d.start, explicit_state ? "" : "froude",
           "the start kinetic energy (at the largest start speed factor) / (total mass x g0 x leg length)",
           kinetic / (M * g0 * h), 0, kMaxStartKineticEnergyRatio,
           "faster than the whole body at Froude number 100");
  if (explicit_state && m.start_state && !m.start_state->muscles.empty()) {
    for (std::size_t i = 0; i < m.muscles.size(); ++i) {
      const MuscleStart& s = m.start_state->muscles[i];
      // The entry for muscle i (entries are in file order, any order of names).
      const SourceItem* item = &d.start_state->item;
      for (const auto& e : d.start_state->muscles)
        if (e.muscle == m.muscles[i].name) item = &e.item;
      c.within(*item, "ce_length_m", "ce_length_m / fibre_length_m", s.ce_length_m / m.muscles[i].fibre_length_m, 0,
               kMaxStartFibreStretch);
      c.within(*item, "path_velocity_m_s", "|path_velocity_m_s| / sqrt(g0 x leg length)",
               std::fabs(s.path_velocity_m_s) / std::sqrt(g0 * h), 0, kMaxStartPathSpeedRatio);
    }
  }
}

}  // namespace strider::model_detail
