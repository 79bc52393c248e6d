strider_test(test_sim sim_world_test.cpp evaluation_test.cpp gait_morph_test.cpp number_mutation_test.cpp)
target_link_libraries(test_sim PRIVATE strider_sim strider_model Threads::Threads)
target_compile_definitions(test_sim PRIVATE STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                           STRIDER_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
                           STRIDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
