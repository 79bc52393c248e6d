#include "common/flags/flag_parser.hpp"

#include <gtest/gtest.h>

namespace strider::flags {
namespace {

const FlagSpec kSpec{{"--db", "--model", "-o"}, {"--json", "--help"}, {"--vary"}};

ParsedFlags parse(std::vector<std::string> args) { return parse_flags(args, kSpec); }

using Kind = FlagProblem::Kind;

TEST(FlagParser, ReadsValuesInlineValuesSwitchesAndRepeatedFlags) {
  const ParsedFlags p = parse({"--db", "a.db", "--model=m.xml", "-o", "out", "--json", "--vary", "vmax=4",
                               "--vary", "vmax=8,12"});
  EXPECT_FALSE(p.first_problem());
  EXPECT_EQ(p.value("--db"), "a.db");
  EXPECT_EQ(p.value("--model"), "m.xml");
  EXPECT_EQ(p.value("-o"), "out");
  EXPECT_TRUE(p.has("--json"));
  EXPECT_FALSE(p.has("--help"));
  EXPECT_EQ(p.lists.at("--vary"), (std::vector<std::string>{"vmax=4", "vmax=8,12"}));
  EXPECT_FALSE(p.value("--nothing"));
}

TEST(FlagParser, ANegativeNumberIsAValue) {
  const ParsedFlags p = parse({"--db", "-0.5"});
  EXPECT_FALSE(p.first_problem());
  EXPECT_EQ(p.value("--db"), "-0.5");
}

TEST(FlagParser, AMissingValueNamesTheFlag) {
  for (const auto& args : {std::vector<std::string>{"--model"}, {"--json", "-o"}}) {
    const auto problem = parse(args).first_problem();
    ASSERT_TRUE(problem) << args.back();
    EXPECT_EQ(problem->kind, Kind::needs_value);
    EXPECT_EQ(problem->flag, args.back());
  }
  // A flag's value is the next argument, whatever it looks like.
  EXPECT_EQ(parse({"--model", "--json"}).value("--model"), "--json");
}

TEST(FlagParser, AFlagGivenTwiceIsAProblem) {
  const auto problem = parse({"--db", "a", "--db", "b"}).first_problem();
  ASSERT_TRUE(problem);
  EXPECT_EQ(problem->kind, Kind::given_twice);
  EXPECT_EQ(problem->flag, "--db");
}

TEST(FlagParser, UnclaimedArgumentsAreExtrasInOrder) {
  const ParsedFlags p = parse({"--population", "100", "--db", "a", "stray", "--json"});
  EXPECT_EQ(p.extras, (std::vector<std::string>{"--population", "100", "stray"}));
  EXPECT_EQ(p.value("--db"), "a");
  EXPECT_TRUE(p.has("--json"));
  ASSERT_TRUE(p.first_problem());
  EXPECT_EQ(p.first_problem()->kind, Kind::unknown_flag);
  EXPECT_EQ(p.first_problem()->flag, "--population");
  const auto stray = parse({"stray", "--bogus"}).first_problem();
  ASSERT_TRUE(stray);
  EXPECT_EQ(stray->kind, Kind::unexpected_argument);
  EXPECT_EQ(stray->flag, "stray");
}

TEST(FlagParser, HelpIsOnlyASwitchWhereDeclared) {
  EXPECT_TRUE(parse({"--help"}).has("--help"));
  const ParsedFlags p = parse_flags(std::vector<std::string>{"--help"}, FlagSpec{{"--db"}, {}, {}});
  EXPECT_EQ(p.extras, (std::vector<std::string>{"--help"}));
}

}  // namespace
}  // namespace strider::flags
