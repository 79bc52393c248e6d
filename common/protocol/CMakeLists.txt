# Wire protocol between the GA server and simulator clients; no sockets.
add_library(strider_protocol crc32c.cpp frame.cpp frame_decoder.cpp byte_reader.cpp auth.cpp token_file.cpp
            version_negotiation.cpp message_codec.cpp)
target_link_libraries(strider_protocol PUBLIC strider_core OpenSSL::Crypto)

# The fuzz target lives here, not in tests/, because fuzz builds configure
# with STRIDER_TESTS=OFF. Seed corpus: tests/fuzz/corpus/frame_decoder/.
strider_fuzz_target(fuzz_frame_decoder
  SOURCES ${PROJECT_SOURCE_DIR}/tests/protocol/fuzz_frame_decoder.cpp
  LIBS strider_protocol)
