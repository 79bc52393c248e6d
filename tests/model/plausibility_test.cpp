// The plausibility limits (docs/model-format.md "Plausibility limits"):
// each extreme kind of model gives a diagnostic naming element, attribute,
// line and limit; every committed model and record, and the test biped
// scaled to a 1 kg bird and a 10 t dinosaur, still loads.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "common/model/model_loader.hpp"
#include "tests/model/model_test_util.hpp"

namespace strider {
namespace {

using test::line_of;
using test::replace_once;
using test::valid_model;

const std::string kSee = " (docs/model-format.md \"Plausibility limits\")";

std::vector<std::string> errors_of(const std::string& text) {
  const auto r = load_model_text(text, "m.xml");
  EXPECT_FALSE(r.ok()) << "loaded, expected an error";
  std::vector<std::string> out;
  if (!r.ok())
    for (const auto& d : r.errors()) out.push_back(d.str());
  return out;
}

// The valid model with one edit gives exactly one diagnostic, at the line
// of the edit, containing every piece of `parts`.
void expect_one(std::string_view from, std::string_view to, const std::vector<std::string>& parts) {
  const std::string text = replace_once(valid_model(), from, to);
  const auto errors = errors_of(text);
  ASSERT_EQ(errors.size(), 1u) << ::testing::PrintToString(errors);
  const std::string prefix = "m.xml:" + std::to_string(line_of(text, to)) + ": ";
  EXPECT_EQ(errors[0].substr(0, prefix.size()), prefix) << errors[0];
  for (const auto& p : parts) EXPECT_NE(errors[0].find(p), std::string::npos) << errors[0] << "\nlacks: " << p;
}

TEST(Plausibility, TinyStepWouldRunForEver) {
  const std::string text = replace_once(valid_model(), "dt_s=\"1e-4\"", "dt_s=\"1e-12\"");
  EXPECT_EQ(errors_of(text),
            std::vector<std::string>{
                "m.xml:6: world attribute 'dt_s': implausible: the number of steps per evaluation (time_limit_s / "
                "dt_s, summed over the step factors, times the start speeds) is 3e+12, above the maximum 1e+07; an "
                "evaluation would not end in reasonable time" + kSee});
}

TEST(Plausibility, StepCountCountsEveryStepFactorAndStartSpeed) {
  // 3 s / 1e-5 s = 3e5 steps; x (1 + 2 + 4) step factors x 9 speeds = 1.9e7.
  const std::string evaluation =
      "<evaluation start_speed_factors=\"1 1 1 1 1 1 1 1 1\" step_factors=\"1 0.5 0.25\"/>\n  <fall ";
  std::string text = replace_once(valid_model(), "dt_s=\"1e-4\"", "dt_s=\"1e-5\"");
  EXPECT_TRUE(load_model_text(text, "m.xml").ok());
  text = replace_once(text, "<fall ", evaluation);
  const auto errors = errors_of(text);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("is 1.89e+07, above the maximum 1e+07"), std::string::npos) << errors[0];
}

TEST(Plausibility, TimeStepAndTimeLimitAndGravity) {
  expect_one("dt_s=\"1e-4\"", "dt_s=\"0.05\"", {"world attribute 'dt_s'", "the step (s) is 0.05, above the maximum 0.01"});
  const std::string long_run = replace_once(valid_model(), "time_limit_s=\"3\"", "time_limit_s=\"1e4\"");
  const auto errors = errors_of(long_run);
  ASSERT_EQ(errors.size(), 2u);  // too many steps, and too long
  EXPECT_NE(errors[1].find("world attribute 'time_limit_s': implausible: the time limit (s) is 10000, above the maximum 60"),
            std::string::npos)
      << errors[1];
  expect_one("<world dt_s", "<world gravity_m_s2=\"200\" dt_s",
             {"world attribute 'gravity_m_s2'", "is 200, above the maximum 98.1"});
}

TEST(Plausibility, FeatherweightSegmentIsRefusedBeforeOdeCanAbort) {
  const std::string text = replace_once(valid_model(), "name=\"foot_left\" role=\"foot\" side=\"left\" mass_kg=\"1\"",
                                        "name=\"foot_left\" role=\"foot\" side=\"left\" mass_kg=\"1e-30\"");
  const auto errors = errors_of(text);
  ASSERT_EQ(errors.size(), 2u) << ::testing::PrintToString(errors);
  const std::string line = std::to_string(line_of(text, "1e-30"));
  EXPECT_EQ(errors[0], "m.xml:" + line +
                           ": segment 'foot_left' attribute 'mass_kg': implausible: the segment's share of the total "
                           "mass is 1.69492e-32, below the minimum 0.0001; the joint solver cannot balance masses "
                           "that far apart" + kSee);
  // Its inertia can no longer be a body of that mass and length either.
  EXPECT_NE(errors[1].find("segment 'foot_left' attribute 'inertia_kg_m2': implausible: inertia / (mass_kg x "
                           "length_m^2) is 2.5e+29, above the maximum 1"),
            std::string::npos)
      << errors[1];
}

TEST(Plausibility, InertiaMustSuitMassAndLength) {
  const std::string foot = "name=\"foot_right\" role=\"foot\" side=\"right\" mass_kg=\"1\" inertia_kg_m2=";
  // m L^2 = 0.04: a ring of radius L is 0.04, a sphere of L/10 across 4e-5.
  expect_one(foot + "\"0.01\"", foot + "\"0.05\"", {"inertia / (mass_kg x length_m^2) is 1.25, above the maximum 1"});
  expect_one(foot + "\"0.01\"", foot + "\"1e-6\"",
             {"segment 'foot_right' attribute 'inertia_kg_m2'", "is 2.5e-05, below the minimum 0.001"});
}

TEST(Plausibility, TotalMassAndBulk) {
  // All masses x 1e-4: 6 g in a 1 m leg.
  std::string text = valid_model();
  text = std::regex_replace(text, std::regex("mass_kg=\"(\\d+)\""), "mass_kg=\"$1e-4\"");
  const auto errors = errors_of(text);
  ASSERT_GE(errors.size(), 2u) << ::testing::PrintToString(errors);
  EXPECT_EQ(errors[0], "m.xml:2: strider_model: implausible: the total mass (kg) is 0.006, below the minimum 0.01" + kSee);
  EXPECT_NE(errors[1].find("the total mass over the cube of the leg length (kg/m^3) is 0.006, below the minimum 1"),
            std::string::npos);
}

TEST(Plausibility, MuscleForceAgainstBodyWeight) {
  const std::string from = "name=\"knee_extensor_left\" group=\"knee_extensor\" side=\"left\" origin_segment=\"thigh_left\" "
                           "origin_x_m=\"0.1\" origin_y_m=\"0.02\" insertion_segment=\"shank_left\" insertion_x_m=\"0.05\" "
                           "insertion_y_m=\"0.02\" fmax_n=\"2000\"";
  std::string to = from;
  to.replace(to.find("2000"), 4, "1e12");
  expect_one(from, to, {"muscle 'knee_extensor_left' attribute 'fmax_n': implausible: fmax x fibre_length_m / total mass (J/kg) is 1.66667e+09, above the maximum 943.396",
                        "fmax is 1.69895e+09 x the body weight"});
}

TEST(Plausibility, MuscleShape) {
  expect_one("name=\"hip_flexor_right\"", "name=\"hip_flexor_right\" curvature_k=\"500\"",
             {"muscle 'hip_flexor_right' attribute 'curvature_k': implausible: curvature_k is 500, above the maximum 10"});
  const std::string left = "name=\"knee_flexor_left\" group=\"knee_flexor\" side=\"left\"";
  EXPECT_NE(valid_model().find(left), std::string::npos);
  const std::string text = std::regex_replace(valid_model(), std::regex("(knee_flexor_left.*)tendon_length_m=\"0.15\""), "$1tendon_length_m=\"1e-6\"");
  const auto errors = errors_of(text);
  ASSERT_EQ(errors.size(), 1u) << ::testing::PrintToString(errors);
  EXPECT_NE(errors[0].find("muscle 'knee_flexor_left' attribute 'tendon_length_m': implausible: tendon_length_m / leg "
                           "length is 1e-06, below the minimum 0.001"),
            std::string::npos)
      << errors[0];
}

TEST(Plausibility, WrapRadius) {
  const std::string closing = "insertion_y_m=\"0.02\" fmax_n=\"2000\" fibre_length_m=\"0.1\" tendon_length_m=\"0.15\" "
                              "vmax_fibre_lengths_per_s=\"8\" serial_strain_at_fmax=\"0.06\" parallel_strain_at_fmax=\"0.6\"/>\n"
                              "  <muscle name=\"knee_flexor_left\"";
  const std::string opened = "insertion_y_m=\"0.02\" fmax_n=\"2000\" fibre_length_m=\"0.1\" tendon_length_m=\"0.15\" "
                             "vmax_fibre_lengths_per_s=\"8\" serial_strain_at_fmax=\"0.06\" parallel_strain_at_fmax=\"0.6\">"
                             "<wrap segment=\"shank_left\" centre_x_m=\"0\" centre_y_m=\"0\" radius_m=\"RADIUS\" direction=\"cw\"/></muscle>\n"
                             "  <muscle name=\"knee_flexor_left\"";
  const auto with_radius = [&](const std::string& r) -> std::string {
    return replace_once(valid_model(), closing, std::regex_replace(opened, std::regex("RADIUS"), r));
  };
  EXPECT_TRUE(load_model_text(with_radius("0.05"), "m.xml").ok());
  const auto big = errors_of(with_radius("1000"));
  ASSERT_EQ(big.size(), 1u);
  EXPECT_NE(big[0].find("wrap in muscle 'knee_extensor_left' attribute 'radius_m': implausible: radius_m / leg length is 1000, above the maximum 0.5"),
            std::string::npos)
      << big[0];
  const auto tiny = errors_of(with_radius("1e-9"));
  ASSERT_EQ(tiny.size(), 1u);
  EXPECT_NE(tiny[0].find("is 1e-09, below the minimum 0.001"), std::string::npos) << tiny[0];
}

TEST(Plausibility, PointsLieOnTheirSegment) {
  expect_one("<contact name=\"toe_left\" segment=\"foot_left\" x_m=\"0.2\"",
             "<contact name=\"toe_left\" segment=\"foot_left\" x_m=\"2000\"",
             {"contact 'toe_left' attribute 'x_m': implausible: the contact's distance from the midpoint of segment "
              "'foot_left', in its lengths, is 9999.5, above the maximum 2"});
}

TEST(Plausibility, ContactStiffnessAndDamping) {
  // k h / (M g0) = 1e5 / 588.6 = 170 in the test model.
  expect_one("contact_stiffness_n_m=\"1e5\"", "contact_stiffness_n_m=\"1e12\"",
             {"world attribute 'contact_stiffness_n_m'", "is 1.69895e+09, above the maximum 1e+06"});
  const auto soft = errors_of(replace_once(valid_model(), "contact_stiffness_n_m=\"1e5\"", "contact_stiffness_n_m=\"100\""));
  ASSERT_FALSE(soft.empty());
  EXPECT_NE(soft[0].find("is 0.169895, below the minimum 10"), std::string::npos) << soft[0];
  expect_one("contact_damping_n_s_m=\"1000\"", "contact_damping_n_s_m=\"1e9\"",
             {"world attribute 'contact_damping_n_s_m'", "the contact damping ratio", "above the maximum 100"});
}

TEST(Plausibility, StartSpeed) {
  const auto errors = errors_of(replace_once(valid_model(), "froude=\"1.5\"", "froude=\"1e6\""));
  ASSERT_EQ(errors.size(), 2u) << ::testing::PrintToString(errors);
  EXPECT_EQ(errors[0], "m.xml:9: start attribute 'froude': implausible: froude is 1e+06, above the maximum 100" + kSee);
  EXPECT_NE(errors[1].find("m.xml:9: start attribute 'froude': implausible: the start kinetic energy (at the largest "
                           "start speed factor) / (total mass x g0 x leg length) is"),
            std::string::npos)
      << errors[1];
  // Froude 60 is allowed by itself, but not at twice the speed.
  const std::string fast = replace_once(valid_model(), "froude=\"1.5\"", "froude=\"60\"");
  ASSERT_TRUE(load_model_text(fast, "m.xml").ok());
  const auto doubled = errors_of(replace_once(fast, "<fall ", "<evaluation start_speed_factors=\"1 2\"/>\n  <fall "));
  ASSERT_EQ(doubled.size(), 1u);
  EXPECT_NE(doubled[0].find("above the maximum 50; faster than the whole body at Froude number 100"), std::string::npos)
      << doubled[0];
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::filesystem::path> committed_models() {
  const std::filesystem::path root = STRIDER_SOURCE_DIR;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(root / "models"))
    if (e.path().extension() == ".xml") files.push_back(e.path());
  for (const auto& e : std::filesystem::recursive_directory_iterator(root / "results"))
    if (e.path().extension() == ".xml") files.push_back(e.path());
  return files;
}

TEST(Plausibility, EveryCommittedModelAndRecordLoads) {
  const auto files = committed_models();
  EXPECT_GE(files.size(), 40u);
  for (const auto& f : files) {
    const auto r = load_model_file(f.string());
    EXPECT_TRUE(r.ok()) << to_string(r.errors());
  }
}

TEST(Plausibility, ExplicitStartStateKineticEnergy) {
  // The fastest committed record, its bodies' speeds x 4: 16x the energy.
  const std::filesystem::path round = std::filesystem::path(STRIDER_SOURCE_DIR) / "results/experiments/homo-before-knee-stop/rounds/round-06.xml";
  std::string text = read(round);
  ASSERT_TRUE(load_model_text(text, "m.xml").ok());
  const std::regex speed("(v[xy]_m_s|omega_rad_s)=\"(-?[0-9.e+-]+)\"");
  std::string scaled;
  auto at = text.cbegin();
  for (std::sregex_iterator it(text.begin(), text.end(), speed), end; it != end; ++it) {
    scaled.append(at, (*it)[0].first);
    scaled += (*it)[1].str() + "=\"" + std::to_string(4 * std::stod((*it)[2].str())) + "\"";
    at = (*it)[0].second;
  }
  scaled.append(at, text.cend());
  const auto errors = errors_of(scaled);
  ASSERT_EQ(errors.size(), 1u) << ::testing::PrintToString(errors);
  EXPECT_NE(errors[0].find(":" + std::to_string(line_of(scaled, "<start_state")) +
                           ": start_state: implausible: the start kinetic energy"),
            std::string::npos)
      << errors[0];
  EXPECT_NE(errors[0].find("above the maximum 50"), std::string::npos) << errors[0];
}

// The test biped scaled geometrically: masses x s, lengths x l, forces
// with the weight, contact spring and damper with it.
std::string scaled_biped(double s, double l) {
  std::string text = valid_model();
  const auto scale = [&](const std::string& pattern, double factor) {
    const std::regex re("(" + pattern + ")=\"(-?[0-9.e+-]+)\"");
    std::string out;
    auto at = text.cbegin();
    for (std::sregex_iterator it(text.begin(), text.end(), re), end; it != end; ++it) {
      out.append(at, (*it)[0].first);
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, "%.17g", factor * std::stod((*it)[2].str()));
      out += (*it)[1].str() + "=\"" + buffer + "\"";
      at = (*it)[0].second;
    }
    out.append(at, text.cend());
    text = out;
  };
  scale("mass_kg", s);
  scale("inertia_kg_m2", s * l * l);
  scale("fmax_n", s);
  scale("contact_stiffness_n_m", s / l);
  scale("contact_damping_n_s_m", s / std::sqrt(l));
  scale("cycle_time_m[a-z]{2}_s", std::sqrt(l));
  scale("length_m|com_x_m|com_y_m|anchor_x_m|anchor_y_m|origin_x_m|origin_y_m|insertion_x_m|insertion_y_m|x_m|y_m|"
        "fibre_length_m|tendon_length_m|min_trunk_com_height_m",
        l);
  return text;
}

TEST(Plausibility, WideEnoughForABirdAndADinosaur) {
  const auto bird = load_model_text(scaled_biped(1.0 / 60, 0.25), "bird.xml");  // 1 kg, 25 cm leg
  ASSERT_TRUE(bird.ok()) << to_string(bird.errors());
  EXPECT_NEAR(bird->total_mass_kg, 1.0, 1e-9);
  const auto dinosaur = load_model_text(scaled_biped(1e4 / 60, 3.5), "dinosaur.xml");  // 10 t, 3.5 m leg
  ASSERT_TRUE(dinosaur.ok()) << to_string(dinosaur.errors());
  EXPECT_NEAR(dinosaur->total_mass_kg, 1e4, 1e-6);
}

}  // namespace
}  // namespace strider
