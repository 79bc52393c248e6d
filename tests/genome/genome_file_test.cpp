#include "common/genome/genome_file.hpp"

#include <gtest/gtest.h>

#include "tests/genome/test_model.hpp"

namespace strider::genome {
namespace {

TEST(GenomeFile, ParsesNumbersAndComments) {
  const auto r = parse_genome_text("# header\n0.5 0.1\n  1e-1\t# tail\n2\n", "g.txt");
  ASSERT_TRUE(r.ok()) << to_string(r.errors());
  EXPECT_EQ(r.value(), (Genome{0.5, 0.1, 0.1, 2}));
}

TEST(GenomeFile, NamesFileLineAndPosition) {
  const auto r = parse_genome_text("0.5\n0.1 abc\n0.2 nan\n", "g.txt");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors().size(), 2u);
  EXPECT_EQ(r.errors()[0].str(), "g.txt:2: 'abc' (value 2) is not a number");
  EXPECT_EQ(r.errors()[1].str(), "g.txt:3: 'nan' (value 4) is not a finite number");
}

TEST(GenomeFile, EmptyIsAnError) {
  const auto r = parse_genome_text("# nothing\n", "g.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors()[0].str(), "g.txt: no genes found");
}

TEST(GenomeFile, MissingFile) {
  const auto r = load_genome_file("/nonexistent/g.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors()[0].str(), "/nonexistent/g.txt: cannot open genome file");
}

TEST(GenomeFile, FormatRoundTrips) {
  const CompiledModel model = testing::genome_test_model();
  const GenomeLayout layout(model);
  Genome g(61, 1.0 / 3.0);
  g[0] = 0.61;
  const auto r = parse_genome_text(format_genome(layout, g), "x");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value(), g);
  // Without a layout: the same numbers, no comments.
  const std::string bare = format_genome(g);
  EXPECT_EQ(bare.find('#'), std::string::npos);
  EXPECT_EQ(bare.substr(0, 5), "0.61\n");
  EXPECT_EQ(parse_genome_text(bare, "bare").value(), g);
}

}  // namespace
}  // namespace strider::genome
