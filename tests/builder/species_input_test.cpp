#include "common/builder/species_input.hpp"

#include <gtest/gtest.h>

namespace strider::builder {
namespace {

TEST(SpeciesInput, ParsesValuesWithProvenance) {
  const auto r = parse_species_text(
      "<species format_version=\"1\" name=\"x\" taxon=\"X y\">\n"
      "  <value name=\"body_mass_kg\" value=\"27.2\" status=\"SOURCED\" note=\"Table 1\"/>\n"
      "  <value name=\"leg_length_m\" value=\"0.864\" status=\"PLACEHOLDER\" note=\"guess\"/>\n"
      "</species>\n",
      "in.xml");
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  EXPECT_EQ(r->name, "x");
  EXPECT_EQ(r->taxon, "X y");
  ASSERT_EQ(r->values.size(), 2u);
  EXPECT_EQ(r->value("body_mass_kg"), 27.2);
  EXPECT_EQ(r->entry("leg_length_m").status, "PLACEHOLDER");
  EXPECT_EQ(r->entry("leg_length_m").line, 3);
  EXPECT_FALSE(r->has("nothing"));
}

TEST(SpeciesInput, ReportsEveryProblemWithItsLine) {
  const auto r = parse_species_text(
      "<species format_version=\"1\" name=\"x\">\n"
      "  <value name=\"a\" value=\"1x\" status=\"SOURCED\" note=\"n\"/>\n"
      "  <value name=\"a\" value=\"1\" status=\"GUESSED\" note=\"\"/>\n"
      "  <item/>\n"
      "</species>\n",
      "in.xml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors().size(), 5u);
  EXPECT_EQ(r.errors()[0].str(), "in.xml:2: value 'a' attribute 'value': missing or not a finite number");
  EXPECT_EQ(r.errors()[1].str(), "in.xml:3: value 'a' attribute 'name': duplicate value name");
  EXPECT_EQ(r.errors()[2].str(), "in.xml:3: value 'a' attribute 'status': must be SOURCED, DERIVED or PLACEHOLDER");
  EXPECT_EQ(r.errors()[3].str(),
            "in.xml:3: value 'a' attribute 'note': missing or empty (name the source, rule or reason)");
  EXPECT_EQ(r.errors()[4].str(), "in.xml:4: item: unknown element (expected <value>)");
}

TEST(SpeciesInput, RejectsWrongRootAndVersion) {
  EXPECT_EQ(parse_species_text("<model/>", "a").errors()[0].str(), "a:1: model: root element must be <species>");
  const auto r = parse_species_text("<species format_version=\"2\" name=\"x\" colour=\"red\"/>", "b");
  ASSERT_EQ(r.errors().size(), 2u);
  EXPECT_EQ(r.errors()[0].str(), "b:1: species attribute 'format_version': must be 1");
  EXPECT_EQ(r.errors()[1].str(), "b:1: species attribute 'colour': unknown attribute");
  EXPECT_EQ(parse_species_text("<species", "c").errors()[0].message.rfind("XML error: ", 0), 0u);
  EXPECT_EQ(load_species_file("/nonexistent/x.xml").errors()[0].str(), "/nonexistent/x.xml: cannot read file");
}

}  // namespace
}  // namespace strider::builder
