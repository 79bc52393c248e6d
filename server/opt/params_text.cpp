#include "server/opt/params_text.hpp"

#include <charconv>
#include <cmath>
#include <set>


namespace strider::opt {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

ParamSetter int_param(int& field) {
  return [&field](std::string_view s) {
    int v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
    field = v;
    return true;
  };
}

ParamSetter double_param(double& field) {
  return [&field](std::string_view s) {
    double v = 0.0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) return false;
    field = v;
    return true;
  };
}

Diagnostics parse_params_text(std::string_view text, std::string_view source,
                              const std::map<std::string_view, ParamSetter>& keys) {
  Diagnostics d;
  std::set<std::string_view> seen;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) {
      d.push_back({std::string(source), line_no, "", "", "expected 'key = value', got '" + std::string(line) + "'"});
      continue;
    }
    const std::string_view key = trim(line.substr(0, eq));
    const std::string_view value = trim(line.substr(eq + 1));
    auto it = keys.find(key);
    if (it == keys.end()) {
      d.push_back({std::string(source), line_no, "", std::string(key), "unknown key"});
      continue;
    }
    if (!seen.insert(it->first).second) {
      d.push_back({std::string(source), line_no, "", std::string(key), "given twice"});
      continue;
    }
    if (!it->second(value))
      d.push_back({std::string(source), line_no, "", std::string(key), "invalid value '" + std::string(value) + "'"});
  }
  return d;
}

}  // namespace strider::opt
