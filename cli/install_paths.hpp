#pragma once
// Where the strider executable finds what it ships with: its own directory,
// and a species' bundled model (models/NAME.xml) or builder input
// (models/species/NAME.xml) from a build tree or an installed
// share/strider/models.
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

// The places a species' model (or, with subdir "species/", its builder
// input models/species/NAME.xml) is looked for, in order.
inline std::vector<std::string> model_candidates(const std::string& exe_dir, const std::string& species,
                                                 const std::string& subdir = "") {
  const std::string file = subdir + service::lower(species) + ".xml";
  std::vector<std::string> c;
#ifdef STRIDER_MODELS_DIR
  c.push_back(std::string(STRIDER_MODELS_DIR) + "/" + file);
#endif
  c.push_back(exe_dir + "/../share/strider/models/" + file);
  // Build trees: build/<dir>/cli/strider -> the source tree's models/.
  std::string up = exe_dir;
  for (int i = 0; i < 4; ++i) {
    up += "/..";
    c.push_back(up + "/models/" + file);
  }
  c.push_back("models/" + file);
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
