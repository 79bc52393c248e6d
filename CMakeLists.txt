cmake_minimum_required(VERSION 3.22)
project(strider VERSION 0.1.0 LANGUAGES CXX)

# Strider: estimates top running speed from a body plan (see README.md).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STRIDER_WERROR "Treat warnings as errors (on in CI)" OFF)
option(STRIDER_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(STRIDER_TESTS "Build tests" ON)
option(STRIDER_BENCH "Build benchmarks" ON)

# Bit-identical results across machines matter more than the last few percent
# of speed: no -ffast-math, no FMA contraction, no -march=native.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off)
# GCC 12 reports false -Wrestrict positives inside std::string (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(STRIDER_WERROR)
  add_compile_options(-Werror)
endif()
# Fuzz builds (clang): everything instrumented for coverage and sanitizers;
# only the fuzz_* executables link libFuzzer's main (see scripts/fuzz.sh).
if(STRIDER_FUZZ)
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
# strider_fuzz_target(NAME SOURCES a.cpp ... LIBS lib ...): a libFuzzer
# target, built only with STRIDER_FUZZ=ON. Seed corpus: tests/fuzz/corpus/NAME/.
function(strider_fuzz_target name)
  cmake_parse_arguments(FZ "" "" "SOURCES;LIBS" ${ARGN})
  if(STRIDER_FUZZ)
    add_executable(${name} ${FZ_SOURCES})
    target_link_libraries(${name} PRIVATE ${FZ_LIBS})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_property(GLOBAL APPEND PROPERTY STRIDER_FUZZ_TARGETS ${name})
  endif()
endfunction()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(pugixml REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(Threads REQUIRED)

# Includes are spelled from the repository root ("common/core/rng.hpp");
# strider_core, which every library links, carries that include directory,
# and tests/layering checks which layer may include which.
add_subdirectory(common)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(cli)

if(STRIDER_BENCH)
  add_subdirectory(bench)
endif()

if(STRIDER_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# fuzz_all builds every libFuzzer target; fuzz_targets.txt lists their paths
# for scripts/fuzz.sh.
if(STRIDER_FUZZ)
  get_property(strider_fuzz_targets GLOBAL PROPERTY STRIDER_FUZZ_TARGETS)
  add_custom_target(fuzz_all DEPENDS ${strider_fuzz_targets})
  set(strider_fuzz_list "")
  foreach(t ${strider_fuzz_targets})
    string(APPEND strider_fuzz_list "${t} $<TARGET_FILE:${t}>\n")
  endforeach()
  file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/fuzz_targets.txt CONTENT "${strider_fuzz_list}")
endif()
