# strider_model: XML model file -> immutable CompiledModel (no ODE).
add_library(strider_model
  source_lines.cpp
  element_reader.cpp
  model_loader.cpp
  model_structure.cpp
  model_plausibility.cpp
  model_variant.cpp
  start_state.cpp
  joint_spin.cpp)
target_link_libraries(strider_model PUBLIC strider_core Eigen3::Eigen PRIVATE pugixml::pugixml)

# The fuzz target is declared here, not in tests/model, because fuzz builds
# configure with STRIDER_TESTS=OFF (tests/ is then not added).
strider_fuzz_target(fuzz_model_loader
  SOURCES ${PROJECT_SOURCE_DIR}/tests/model/fuzz_model_loader.cpp
  LIBS strider_model)
