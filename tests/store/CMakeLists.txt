strider_test(test_store migrations_test.cpp writer_test.cpp store_test.cpp server_writes_test.cpp
             campaign_store_test.cpp rewind_test.cpp)
target_link_libraries(test_store PRIVATE strider_store strider_opt)

# Scale benchmark (not a test): fills a database with N individuals and times
# the status and best-per-species queries. Run by hand, see docs/optimiser.md.
add_executable(bench_store_scale bench_store_scale.cpp)
target_link_libraries(bench_store_scale PRIVATE strider_flags strider_store strider_opt)
