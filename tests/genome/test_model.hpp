#pragma once
// A CompiledModel with the 12 muscles of the biped (names and mirrors only),
// enough for genome tests without the XML loader.
#include "common/model/model.hpp"

namespace strider::testing {

inline CompiledModel genome_test_model() {
  CompiledModel m;
  m.genome = {0.4, 0.8, 0.0, 1.0};
  const char* groups[] = {"hip_extensor", "hip_flexor", "knee_extensor",
                          "knee_flexor", "ankle_extensor", "ankle_flexor"};
  for (const char* side : {"left", "right"}) {
    for (const char* g : groups) {
      Muscle mu;
      mu.group = g;
      mu.name = std::string(g) + "_" + side;
      mu.side = std::string(side) == "left" ? Side::kLeft : Side::kRight;
      m.muscles.push_back(mu);
    }
  }
  for (std::size_t i = 0; i < 12; ++i) m.muscles[i].mirror = MuscleIndex((i + 6) % 12);
  return m;
}

}  // namespace strider::testing
