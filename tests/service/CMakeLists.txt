# strider run/status/best/export/local: the built `strider` binary driven on
# databases filled through the store API; the end-to-end `local` test also
# runs strider-server and strider-client.
strider_test(test_service_cli service_cli_test.cpp)
add_dependencies(test_service_cli strider)
target_link_libraries(test_service_cli PRIVATE strider_store strider_opt strider_objective strider_model strider_genome
                      strider_sim nlohmann_json::nlohmann_json)
target_compile_definitions(test_service_cli PRIVATE STRIDER_BIN="$<TARGET_FILE:strider>"
                           STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

strider_test(test_service_local service_local_test.cpp)
add_dependencies(test_service_local strider strider-server strider-client)
target_compile_definitions(test_service_local PRIVATE STRIDER_BIN="$<TARGET_FILE:strider>"
                           STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
