add_library(strider_core diagnostic.cpp rng.cpp sha256.cpp denormals.cpp byte_codec.cpp exact_number.cpp spawn.cpp)
target_link_libraries(strider_core PUBLIC OpenSSL::Crypto)
target_include_directories(strider_core PUBLIC ${PROJECT_SOURCE_DIR})
