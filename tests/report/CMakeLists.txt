# strider report on a fixture of real campaign records (records/, made by
# make_fixtures.py); draws the figures too, so it needs python3-matplotlib.
strider_test(test_report report_test.cpp)
add_dependencies(test_report strider)
target_link_libraries(test_report PRIVATE strider_campaign strider_model strider_genome strider_sim strider_core strider_store
                      strider_builder nlohmann_json::nlohmann_json)
target_compile_definitions(test_report PRIVATE STRIDER_BIN="$<TARGET_FILE:strider>"
                           STRIDER_REPORT_RECORDS="${CMAKE_CURRENT_SOURCE_DIR}/records")
