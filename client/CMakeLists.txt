# strider-client: the stateless simulator client (docs/client.md).

# What goes into the build fingerprint besides the ODE build (strider_sim):
# the flags that can change a floating-point result (warnings left out).
get_directory_property(strider_client_opts COMPILE_OPTIONS)
set(strider_client_flags "${CMAKE_BUILD_TYPE}")
string(TOUPPER "${CMAKE_BUILD_TYPE}" strider_client_bt)
foreach(f ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${strider_client_bt}} ${strider_client_opts})
  if(NOT f MATCHES "^-W")
    string(APPEND strider_client_flags " ${f}")
  endif()
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/client_build_info.hpp CONTENT
  "#pragma once\n#define STRIDER_BUILD_FLAGS \"@strider_client_flags@\"\n"
  @ONLY)

add_library(strider_client
  client_options.cpp
  build_fingerprint.cpp
  backoff.cpp
  result_buffer.cpp
  lease_book.cpp
  model_cache.cpp
  item_evaluator.cpp
  isolated_evaluation.cpp
  evaluator_pool.cpp
  connection.cpp
  client.cpp)
target_include_directories(strider_client PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(strider_client
  PUBLIC strider_protocol strider_sim strider_model strider_objective strider_genome strider_core
         Boost::boost Threads::Threads)

add_executable(strider-client client_main.cpp)
target_link_libraries(strider-client PRIVATE strider_client)
install(TARGETS strider-client RUNTIME DESTINATION bin)
