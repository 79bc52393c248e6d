#pragma once
// Header-only: cli/CMakeLists.txt compiles only cmd_*.cpp files.
// Minimal flag parsing for subcommands: "--name value" or "--name=value" for
// flags that take a value, "--name" for switches. Unknown flags, missing
// values and repeated flags are errors (returned, not thrown).
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>
#include <cerrno>
#include <cstdlib>

namespace strider::cli {

struct FlagSpec {
  std::set<std::string> with_value;  // e.g. {"--model", "--genome"}
  std::set<std::string> switches;    // e.g. {"--json", "--help"}
};

struct ParsedArgs {
  std::map<std::string, std::string> values;
  std::set<std::string> switches;
  std::string error;  // empty when parsing succeeded

  bool has(const std::string& flag) const { return values.count(flag) || switches.count(flag); }
  std::optional<std::string> value(const std::string& flag) const;
};

// args[0] is the subcommand name and is skipped.
ParsedArgs parse_args(const std::vector<std::string>& args, const FlagSpec& spec);

// Parses a non-negative decimal integer that fits in 64 bits ("bad seed" otherwise).
std::optional<unsigned long long> parse_u64(const std::string& text);

inline std::optional<std::string> ParsedArgs::value(const std::string& flag) const {
  auto it = values.find(flag);
  if (it == values.end()) return std::nullopt;
  return it->second;
}

inline ParsedArgs parse_args(const std::vector<std::string>& args, const FlagSpec& spec) {
  ParsedArgs out;
  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string flag = args[i];
    std::optional<std::string> inline_value;
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
    }
    if (spec.with_value.count(flag)) {
      if (out.values.count(flag)) {
        out.error = "flag " + flag + " given twice";
        return out;
      }
      if (inline_value) {
        out.values[flag] = *inline_value;
      } else if (i + 1 < args.size()) {
        out.values[flag] = args[++i];
      } else {
        out.error = "flag " + flag + " needs a value";
        return out;
      }
    } else if (spec.switches.count(flag) && !inline_value) {
      out.switches.insert(flag);
    } else if (flag.rfind("-", 0) == 0) {
      out.error = "unknown flag '" + args[i] + "'";
      return out;
    } else {
      out.error = "unexpected argument '" + args[i] + "'";
      return out;
    }
  }
  return out;
}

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
