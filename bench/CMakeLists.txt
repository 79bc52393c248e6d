# Simulation benchmark: plain std::chrono, prints "name: value" lines.
add_executable(strider-bench-sim bench_sim.cpp)
target_link_libraries(strider-bench-sim PRIVATE strider_flags strider_sim strider_model strider_genome)
target_compile_definitions(strider-bench-sim PRIVATE STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# Coordinator benchmark: a real strider-server under N in-process fake
# clients (protocol library, one Asio thread); prints "name: value" lines.
add_executable(strider-bench-coordinator bench_coordinator.cpp)
target_link_libraries(strider-bench-coordinator PRIVATE strider_flags strider_protocol strider_store strider_opt
                      strider_objective Boost::boost Threads::Threads)
target_compile_definitions(strider-bench-coordinator PRIVATE STRIDER_SERVER_BIN="$<TARGET_FILE:strider-server>")
add_dependencies(strider-bench-coordinator strider-server)
# Search benchmark: an optimiser driven with in-process evaluation on all
# cores; prints "name: value" lines (docs/optimiser.md has the table).
add_executable(strider-bench-search bench_search.cpp)
target_link_libraries(strider-bench-search PRIVATE strider_flags strider_opt strider_sim strider_model strider_genome Threads::Threads)
target_compile_definitions(strider-bench-search PRIVATE STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# Crash-isolation benchmark: in-process, fork per item and the client's
# persistent evaluation child, interleaved; prints "name: value" lines
# (docs/client.md "Crash isolation" has the figures).
add_executable(strider-bench-isolation bench_isolation.cpp)
target_link_libraries(strider-bench-isolation PRIVATE strider_flags strider_client)
target_compile_definitions(strider-bench-isolation PRIVATE STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
