cmake_minimum_required(VERSION 3.22)
project(roboemu VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROBOEMU_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROBOEMU_TSAN "Build with ThreadSanitizer" OFF)
option(ROBOEMU_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(ROBOEMU_NATIVE "Tune for the build machine (-march=native)" ON)
option(ROBOEMU_FUZZ "Build the libFuzzer targets of tests/fuzz (clang, ASan + UBSan)" OFF)

add_compile_options(-Wall -Wextra -Werror)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false maybe-uninitialized warnings inside Eigen's AVX-512
  # packet code (and plain uninitialized ones under the sanitizers).
  add_compile_options(-Wno-maybe-uninitialized -Wno-uninitialized)
endif()
if(ROBOEMU_NATIVE)
  add_compile_options(-march=native)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-Wthread-safety)
endif()
if(ROBOEMU_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ROBOEMU_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ROBOEMU_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  # Coverage instrumentation everywhere; only the fuzz binaries link libFuzzer.
  # Not pointer-overflow: Eigen 3.4 offsets the null data pointer of an empty
  # matrix when it takes a block of it (clang's UBSan reports it, GCC's not).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=pointer-overflow -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ROBOEMU_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(absl CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(GTest CONFIG REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)

include(CTest)
include(GoogleTest)

set(ROBOEMU_TEST_TMPDIR ${CMAKE_BINARY_DIR}/test_tmp)
file(MAKE_DIRECTORY ${ROBOEMU_TEST_TMPDIR})

# roboemu_add_test(NAME SOURCES... LIBS...): one gtest binary registered with CTest.
# RUNS_BINARIES: the test starts this build's roboemu-server and roboemu,
# found through ROBOEMU_SERVER_BINARY and ROBOEMU_CLI_PATH.
function(roboemu_add_test name)
  cmake_parse_arguments(ARG "RUNS_BINARIES" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  if(ARG_RUNS_BINARIES)
    target_compile_definitions(${name} PRIVATE
      ROBOEMU_SERVER_BINARY="$<TARGET_FILE:roboemu-server>"
      ROBOEMU_CLI_PATH="$<TARGET_FILE:roboemu>")
    add_dependencies(${name} roboemu-server roboemu)
  endif()
  # Tests write scratch files under the build tree, not the machine's /tmp.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300
    ENVIRONMENT "TEST_TMPDIR=${ROBOEMU_TEST_TMPDIR}")
endfunction()

include_directories(${PROJECT_SOURCE_DIR})

add_subdirectory(core)
foreach(dir proto api server client tests bench)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    if(NOT dir STREQUAL "bench" OR ROBOEMU_BUILD_BENCH)
      add_subdirectory(${dir})
    endif()
  endif()
endforeach()
# Fuzz targets; their corpus replays run in every build (tests/fuzz/CMakeLists.txt).
if(EXISTS ${PROJECT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt AND TARGET roboemu_client_lib)
  add_subdirectory(tests/fuzz)
endif()
