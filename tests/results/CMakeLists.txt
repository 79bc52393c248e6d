# The committed results (results/) re-simulate bit for bit on this build.
strider_test(test_results committed_results_test.cpp)
target_link_libraries(test_results PRIVATE strider_campaign strider_model strider_genome strider_sim strider_core strider_store
                      nlohmann_json::nlohmann_json)
target_compile_definitions(test_results PRIVATE STRIDER_RESULTS_DIR="${PROJECT_SOURCE_DIR}/results")
