#pragma once
// The one command-line parser of Strider's executables (strider, strider-server,
// strider-client), on CLI11. A command declares its flags; parse_flags reads
// "--name value", "--name=value" and (for one-letter flags) "-o value", and
// "--name" for a switch. It reports what it could not place, and the caller
// words the message in its executable's style, naming the flag.
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace strider::flags {

struct FlagSpec {
  std::set<std::string> with_value;  // given at most once, e.g. {"--model", "-o"}
  std::set<std::string> switches;    // e.g. {"--json", "--help"}
  std::set<std::string> repeated{};  // may be given many times, each with a value, e.g. {"--vary"}
};

// The first structural problem. The flag is as declared ("--db"); for an
// unknown flag or a stray argument, as written ("--bogus", "x").
struct FlagProblem {
  enum class Kind { needs_value, given_twice, unknown_flag, unexpected_argument };
  Kind kind;
  std::string flag;
};

struct ParsedFlags {
  std::map<std::string, std::string> values;
  std::map<std::string, std::vector<std::string>> lists;  // the repeated flags' values, in order
  std::set<std::string> switches;
  // Every argument no flag claimed, in order ("--population", "100", ...): a
  // command that passes flags on to another reads them from here.
  std::vector<std::string> extras;
  // A value missing or a flag given twice; absent when the arguments parsed
  // (extras are not problems until the caller says so: first_extra_problem).
  std::optional<FlagProblem> problem;

  bool has(const std::string& flag) const { return values.count(flag) || switches.count(flag) || lists.count(flag); }
  std::optional<std::string> value(const std::string& flag) const;
  // problem, else the first extra as an unknown flag or unexpected argument.
  std::optional<FlagProblem> first_problem() const;
};

ParsedFlags parse_flags(std::span<const std::string> args, const FlagSpec& spec);

// The plain wording of a problem, naming the flag ("--budget needs a value",
// "unknown flag --bogus"): the benchmarks'. strider, strider-server and
// strider-client word theirs in their documented styles.
std::string describe_problem(const FlagProblem& problem);

// A command line of positional arguments only (the benchmarks'): --help or
// -h prints `usage` on stdout (status 0); an argument that looks like a flag,
// or more than `max` arguments, is a usage error: "PROGRAM: why" and the
// usage on stderr (status 2). Returns the arguments, or the status to exit with.
std::variant<std::vector<std::string>, int> positional_arguments(int argc, char** argv, const char* program,
                                                                 const char* usage, std::size_t max);

}  // namespace strider::flags
