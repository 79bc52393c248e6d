#include "common/flags/flag_parser.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

namespace strider::flags {

std::optional<std::string> ParsedFlags::value(const std::string& flag) const {
  const auto it = values.find(flag);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

std::optional<FlagProblem> ParsedFlags::first_problem() const {
  if (problem) return problem;
  if (extras.empty()) return std::nullopt;
  const std::string& first = extras.front();
  const bool flag_like = first.size() > 1 && first[0] == '-';
  return FlagProblem{flag_like ? FlagProblem::Kind::unknown_flag : FlagProblem::Kind::unexpected_argument, first};
}

ParsedFlags parse_flags(std::span<const std::string> args, const FlagSpec& spec) {
  CLI::App app;
  app.set_help_flag();      // --help is a switch like any other, where a command declares it
  app.allow_extras(true);   // unclaimed arguments are reported (or passed on), not thrown
  std::map<std::string, std::string> values;
  std::map<std::string, std::vector<std::string>> lists;
  std::map<std::string, bool> switches;
  for (const std::string& name : spec.with_value)
    app.add_option(name, values[name])->expected(1)->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  for (const std::string& name : spec.repeated) app.add_option(name, lists[name])->allow_extra_args(false);
  for (const std::string& name : spec.switches) app.add_flag(name, switches[name]);

  ParsedFlags out;
  // CLI11 reads the arguments back to front.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    // ArgumentMismatch ("--db: 1 required TEXT missing", "--db: At Most 1
    // required but received 2") names the option before the colon.
    const std::string what = e.what();
    const std::string flag = what.substr(0, what.find(':'));
    const bool twice = what.find("At Most") != std::string::npos;
    out.problem = FlagProblem{twice ? FlagProblem::Kind::given_twice : FlagProblem::Kind::needs_value, flag};
    return out;
  }
  for (const std::string& name : spec.with_value)
    if (app.count(name) > 0) out.values[name] = values[name];
  for (const std::string& name : spec.repeated)
    if (app.count(name) > 0) out.lists[name] = lists[name];
  for (const std::string& name : spec.switches)
    if (app.count(name) > 0) out.switches.insert(name);
  out.extras = app.remaining();
  return out;
}

std::string describe_problem(const FlagProblem& problem) {
  switch (problem.kind) {
    case FlagProblem::Kind::needs_value: return problem.flag + " needs a value";
    case FlagProblem::Kind::given_twice: return problem.flag + " given twice";
    case FlagProblem::Kind::unknown_flag: return "unknown flag " + problem.flag;
    case FlagProblem::Kind::unexpected_argument: return "unexpected argument " + problem.flag;
  }
  return {};
}

std::variant<std::vector<std::string>, int> positional_arguments(int argc, char** argv, const char* program,
                                                                 const char* usage, std::size_t max) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const ParsedFlags a = parse_flags(args, {{}, {"--help", "-h"}, {}});
  if (a.has("--help") || a.has("-h")) {
    std::printf("%s", usage);
    return 0;
  }
  const auto usage_error = [&](const std::string& why) {
    std::fprintf(stderr, "%s: %s\n%s", program, why.c_str(), usage);
    return 2;
  };
  for (const std::string& arg : a.extras)
    if (arg.size() > 1 && arg[0] == '-') return usage_error(describe_problem({FlagProblem::Kind::unknown_flag, arg}));
  if (a.extras.size() > max) return usage_error(describe_problem({FlagProblem::Kind::unexpected_argument, a.extras[max]}));
  return a.extras;
}

}  // namespace strider::flags
