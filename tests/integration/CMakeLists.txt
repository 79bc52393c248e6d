# Multi-process integration and fault tests: the built strider-server,
# strider-client and strider executables on 127.0.0.1 (and in network
# namespaces the test creates). See docs/testing.md.
function(strider_integration_test name)
  strider_test(${name} ${ARGN})
  add_dependencies(${name} strider strider-server strider-client strider-client-faults)
  target_link_libraries(${name} PRIVATE strider_store strider_opt strider_objective strider_model strider_genome
                        strider_sim strider_protocol nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    STRIDER_BIN="$<TARGET_FILE:strider>"
    STRIDER_SERVER_BIN="$<TARGET_FILE:strider-server>"
    STRIDER_CLIENT_BIN="$<TARGET_FILE:strider-client>"
    STRIDER_CLIENT_FAULTS_BIN="$<TARGET_FILE:strider-client-faults>"
    STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
    STRIDER_RECORDS_DIR="${PROJECT_SOURCE_DIR}/tests/report/records")
endfunction()

strider_integration_test(test_integration_loopback loopback_test.cpp)
strider_integration_test(test_integration_bad_input bad_input_test.cpp)
strider_integration_test(test_integration_faults faults_test.cpp)
strider_integration_test(test_integration_netns netns_test.cpp)
strider_integration_test(test_integration_campaign campaign_test.cpp)
strider_integration_test(test_integration_dashboard dashboard_test.cpp)
