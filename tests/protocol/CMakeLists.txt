strider_test(test_protocol crc32c_test.cpp frame_test.cpp frame_decoder_test.cpp byte_reader_test.cpp
             message_codec_test.cpp auth_test.cpp version_negotiation_test.cpp handshake_test.cpp token_file_test.cpp)
target_link_libraries(test_protocol PRIVATE strider_protocol)

# Encode/decode throughput; prints figures, asserts nothing, not a ctest.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_protocol protocol_bench.cpp)
  target_link_libraries(bench_protocol PRIVATE strider_protocol benchmark::benchmark)
endif()
