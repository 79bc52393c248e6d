# strider_builder tests. The model checks need the loader and path geometry;
# the simulation checks need strider_sim.
strider_test(test_builder species_input_test.cpp cone_inertia_test.cpp model_builder_test.cpp)
target_link_libraries(test_builder PRIVATE strider_builder)
target_compile_definitions(test_builder PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

strider_test(test_builder_models model_checks_test.cpp flexor_torque_test.cpp start_torque_test.cpp)
target_link_libraries(test_builder_models PRIVATE strider_builder strider_model strider_path strider_muscle)
target_compile_definitions(test_builder_models PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

strider_test(test_builder_sim model_sim_test.cpp passive_range_test.cpp)
target_link_libraries(test_builder_sim PRIVATE strider_sim strider_model strider_genome)
target_compile_definitions(test_builder_sim PRIVATE STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
