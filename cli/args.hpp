#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// The subcommands' flags, parsed by the executables' one parser
// (common/flags, CLI11): "--name value" or "--name=value" for flags that
// take a value, "--name" for switches. Unknown flags, missing values and
// repeated flags are errors (returned, not thrown), worded here.
#include <cerrno>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "common/flags/flag_parser.hpp"

namespace strider::cli {

using flags::FlagSpec;

struct ParsedArgs {
  std::map<std::string, std::string> values;
  std::set<std::string> switches;
  std::string error;  // empty when parsing succeeded

  bool has(const std::string& flag) const { return values.count(flag) || switches.count(flag); }
  std::optional<std::string> value(const std::string& flag) const;
};

// The strider wording of a command-line problem: "flag --model needs a value".
inline std::string describe(const flags::FlagProblem& p) {
  switch (p.kind) {
    case flags::FlagProblem::Kind::needs_value: return "flag " + p.flag + " needs a value";
    case flags::FlagProblem::Kind::given_twice: return "flag " + p.flag + " given twice";
    case flags::FlagProblem::Kind::unknown_flag: return "unknown flag '" + p.flag + "'";
    case flags::FlagProblem::Kind::unexpected_argument: return "unexpected argument '" + p.flag + "'";
  }
  return {};
}

// args[0] is the subcommand name and is skipped.
inline ParsedArgs parse_args(const std::vector<std::string>& args, const FlagSpec& spec) {
  const flags::ParsedFlags parsed =
      flags::parse_flags(std::span(args).subspan(args.empty() ? 0 : 1), spec);
  ParsedArgs out;
  if (const auto problem = parsed.first_problem()) {
    out.error = describe(*problem);
    return out;
  }
  out.values = parsed.values;
  out.switches = parsed.switches;
  return out;
}

inline std::optional<std::string> ParsedArgs::value(const std::string& flag) const {
  auto it = values.find(flag);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

// Parses a non-negative decimal integer that fits in 64 bits ("bad seed" otherwise).
inline std::optional<unsigned long long> parse_u64(const std::string& text) {
  if (text.empty() || text.size() > 20) return std::nullopt;
  for (char c : text)
    if (c < '0' || c > '9') return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (errno == ERANGE || *end != '\0') return std::nullopt;
  return v;
}

}  // namespace strider::cli
