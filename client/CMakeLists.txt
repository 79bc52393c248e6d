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

# The command line, built twice: the release client, and a test build whose
# command line also takes the fault-injection flags (docs/client.md).
add_library(strider_client_options client_options.cpp)
target_link_libraries(strider_client_options PUBLIC strider_client PRIVATE strider_flags)
add_executable(strider-client client_main.cpp)
target_link_libraries(strider-client PRIVATE strider_client_options)
install(TARGETS strider-client RUNTIME DESTINATION bin)

if(STRIDER_TESTS)
  add_library(strider_client_options_faults client_options.cpp)
  target_link_libraries(strider_client_options_faults PUBLIC strider_client PRIVATE strider_flags)
  target_compile_definitions(strider_client_options_faults PRIVATE STRIDER_CLIENT_FAULT_INJECTION=1)
  add_executable(strider-client-faults client_main.cpp)
  target_link_libraries(strider-client-faults PRIVATE strider_client_options_faults)
endif()
