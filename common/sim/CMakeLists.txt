# The simulator: the only library that includes ODE.
if(NOT TARGET strider_muscle OR NOT TARGET strider_path)
  message(STATUS "strider_sim: waiting for strider_muscle and strider_path")
  return()
endif()
add_library(strider_sim ode_runtime.cpp sim_world.cpp evaluation.cpp gait_quality.cpp gait_morph.cpp)
target_link_libraries(strider_sim PUBLIC strider_genome strider_model strider_core Eigen3::Eigen
                      PRIVATE strider_muscle strider_path PkgConfig::ODE)

# The number-mutating fuzz target (tests/sim/fuzz_model_numbers.cpp); declared
# here because fuzz builds configure without tests/.
if(EXISTS ${PROJECT_SOURCE_DIR}/tests/sim/fuzz_model_numbers.cpp)
  strider_fuzz_target(fuzz_model_numbers
    SOURCES ${PROJECT_SOURCE_DIR}/tests/sim/fuzz_model_numbers.cpp
    LIBS strider_sim strider_model)
endif()
