# The simulator: the only library that includes ODE.
if(NOT TARGET strider_muscle OR NOT TARGET strider_path)
  message(STATUS "strider_sim: waiting for strider_muscle and strider_path")
  return()
endif()
add_library(strider_sim ode_runtime.cpp sim_world.cpp evaluation.cpp gait_quality.cpp gait_morph.cpp)
target_link_libraries(strider_sim PUBLIC strider_genome strider_model strider_core Eigen3::Eigen
                      PRIVATE strider_muscle strider_path PkgConfig::ODE)
