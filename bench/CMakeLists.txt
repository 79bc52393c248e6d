# Simulation benchmark: plain std::chrono, prints "name: value" lines.
if(TARGET strider_sim AND TARGET strider_model)
  add_executable(strider-bench-sim bench_sim.cpp)
  target_link_libraries(strider-bench-sim PRIVATE strider_sim strider_model strider_genome)
  target_compile_definitions(strider-bench-sim PRIVATE STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
endif()
