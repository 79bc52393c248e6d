# The simulator: the only library that includes ODE (tests/layering).
add_library(strider_sim ode_runtime.cpp sim_world.cpp evaluation.cpp gait_quality.cpp gait_morph.cpp)
target_link_libraries(strider_sim PUBLIC strider_genome strider_model strider_core Eigen3::Eigen
                      PRIVATE strider_muscle strider_path PkgConfig::ODE)
target_compile_definitions(strider_sim PRIVATE STRIDER_ODE_VERSION="${ODE_VERSION}")

# The number-mutating fuzz target (tests/sim/fuzz_model_numbers.cpp); declared
# here because fuzz builds configure without tests/.
strider_fuzz_target(fuzz_model_numbers
  SOURCES ${PROJECT_SOURCE_DIR}/tests/sim/fuzz_model_numbers.cpp
  LIBS strider_sim strider_model)
