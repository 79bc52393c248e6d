strider_test(test_cli cli_simulate_test.cpp)
add_dependencies(test_cli strider)
target_compile_definitions(test_cli PRIVATE STRIDER_BIN="$<TARGET_FILE:strider>"
                           STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
strider_test(test_cli_sweep cli_sweep_test.cpp)
add_dependencies(test_cli_sweep strider)
target_compile_definitions(test_cli_sweep PRIVATE STRIDER_BIN="$<TARGET_FILE:strider>"
                           STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
strider_test(test_cli_campaign_settings campaign_settings_json_test.cpp)
target_link_libraries(test_cli_campaign_settings PRIVATE strider_store nlohmann_json::nlohmann_json)
