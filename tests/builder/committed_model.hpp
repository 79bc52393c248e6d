#pragma once
// A committed model (models/NAME.xml), loaded as the builder tests use it.
#include <stdexcept>
#include <string>

#include "common/model/model_loader.hpp"
#include "tests/builder/species_list.hpp"

namespace strider::builder::testing {

// Throws if the model does not load: gtest reports an exception as a
// failure of the test that threw it.
inline CompiledModel load_committed_model(const std::string& name) {
  auto m = load_model_file(source_path("models/" + name + ".xml"));
  if (!m.ok()) throw std::runtime_error(name + "\n" + to_string(m.errors()));
  return m.value();
}

}  // namespace strider::builder::testing
