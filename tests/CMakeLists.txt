# One test file per source file; each directory's tests register themselves.
include(GoogleTest)
function(strider_test name)
  add_executable(${name} ${ARGN})
  # Tests sit above every layer and include tests/support/ from the root.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # strider_core: tests/support/child_process.hpp starts processes with its spawn.
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main strider_core)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()
foreach(dir core flags muscle path model genome sim cli builder protocol opt store sched server http campaign client service
        integration results report cluster layering)
  add_subdirectory(${dir})
endforeach()
