strider_test(test_server server_protocol_test.cpp server_run_test.cpp spot_check_test.cpp run_rewind_test.cpp
             lease_expiry_test.cpp verification_vote_test.cpp plan_retry_test.cpp server_command_line_test.cpp)
target_link_libraries(test_server PRIVATE strider_server strider_objective)
# The restart test runs the real executable as a child process.
add_dependencies(test_server strider-server)
target_compile_definitions(test_server PRIVATE STRIDER_SERVER_EXE="$<TARGET_FILE:strider-server>")
