#pragma once
// Where the strider executable finds what it ships with: its own directory,
// a species' bundled model (models/NAME.xml) or builder input
// (models/species/NAME.xml), and the bundled scripts, from a build tree or an
// installed share/strider.
#include <unistd.h>

#include <optional>
#include <string>
#include <vector>

#include "cli/service_db.hpp"

namespace strider::cli {

inline std::string dirname_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

inline std::string executable_dir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  return dirname_of(std::string(buf, static_cast<std::size_t>(n)));
}

// The places the bundled models (models/) are looked for, in order.
inline std::vector<std::string> models_dir_candidates(const std::string& exe_dir) {
  std::vector<std::string> c;
#ifdef STRIDER_MODELS_DIR
  c.push_back(STRIDER_MODELS_DIR);
#endif
  c.push_back(exe_dir + "/../share/strider/models");
  // Build trees: build/<dir>/cli/strider -> the source tree's models/.
  std::string up = exe_dir;
  for (int i = 0; i < 4; ++i) {
    up += "/..";
    c.push_back(up + "/models");
  }
  c.push_back("models");
  return c;
}

// The places a species' model (or, with subdir "species/", its builder
// input models/species/NAME.xml) is looked for, in order.
inline std::vector<std::string> model_candidates(const std::string& exe_dir, const std::string& species,
                                                 const std::string& subdir = "") {
  std::vector<std::string> c;
  for (const auto& dir : models_dir_candidates(exe_dir))
    c.push_back(dir + "/" + subdir + service::lower(species) + ".xml");
  return c;
}

// The places a bundled script (scripts/NAME) is looked for, in order: the
// source tree the build was made from, an installed share/strider/scripts,
// the source tree above a build directory.
inline std::vector<std::string> script_candidates(const std::string& exe_dir, const std::string& script) {
  std::vector<std::string> c;
#ifdef STRIDER_SCRIPTS_DIR
  c.push_back(std::string(STRIDER_SCRIPTS_DIR) + "/" + script);
#endif
  c.push_back(exe_dir + "/../share/strider/scripts/" + script);
  std::string up = exe_dir;
  for (int i = 0; i < 4; ++i) {
    up += "/..";
    c.push_back(up + "/scripts/" + script);
  }
  return c;
}

// The first existing candidate, or nothing.
inline std::optional<std::string> first_existing(const std::vector<std::string>& candidates) {
  for (const auto& c : candidates)
    if (service::file_exists(c)) return c;
  return std::nullopt;
}

inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace strider::cli
