#pragma once
// The eight species whose models are committed (models/README.md).
#include <array>
#include <fstream>
#include <sstream>
#include <string>

namespace strider::builder::testing {

inline const std::array<const char*, 8> kSpecies = {"dromaius",     "struthio",      "homo",
                                                    "compsognathus", "velociraptor", "dilophosaurus",
                                                    "allosaurus",    "tyrannosaurus"};

inline std::string source_path(const std::string& relative) {
  return std::string(STRIDER_SOURCE_DIR) + "/" + relative;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace strider::builder::testing
