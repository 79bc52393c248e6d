strider_test(test_core rng_test.cpp diagnostic_test.cpp sha256_test.cpp byte_codec_test.cpp exact_number_test.cpp)
target_link_libraries(test_core PRIVATE strider_core)
