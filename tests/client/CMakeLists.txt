strider_test(test_client backoff_test.cpp result_buffer_test.cpp lease_book_test.cpp client_options_test.cpp
             item_evaluator_test.cpp isolated_evaluation_test.cpp client_session_test.cpp client_process_test.cpp fake_server.cpp)
# The options tests parse the fault-injection flags too: the test build's parser.
target_link_libraries(test_client PRIVATE strider_client_options_faults)
target_compile_definitions(test_client PRIVATE STRIDER_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
                           STRIDER_CLIENT_EXE="$<TARGET_FILE:strider-client>"
                           STRIDER_CLIENT_FAULTS_EXE="$<TARGET_FILE:strider-client-faults>")
add_dependencies(test_client strider-client strider-client-faults)
