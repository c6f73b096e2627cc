cmake_minimum_required(VERSION 3.22)
project(fwuav VERSION 0.1.0 DESCRIPTION "Fixed-wing UAV access points: simulator and multi-agent DDQN" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(FWUAV_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(FWUAV_BUILD_BENCH "Build the Google Benchmark binary fwuav_bench" ON)
option(FWUAV_NATIVE "Compile for this machine's CPU (-march=native)" ON)
option(FWUAV_WITH_OPENBLAS "Let Eigen hand its matrix products to OpenBLAS" OFF)
option(FWUAV_WITH_MPI "Distribute sweeps over MPI ranks (OpenMPI)" OFF)
option(FWUAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FWUAV_BUILD_FUZZERS "Build the libFuzzer harnesses under fuzz/ (needs clang)" OFF)
option(FWUAV_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(FWUAV_WITH_PYTHON "Build the Python package fwuav (pybind11 extension) into build/*/python" OFF)
if(FWUAV_WITH_PYTHON)
  # The static libraries end up in a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-adds the source does not spell out: a * b + c rounds twice in every build
# type, so Debug, Release and sanitizer builds compute the same bits (scripts/test.sh checks).
add_compile_options(-ffp-contract=off)
if(FWUAV_WERROR)
  add_compile_options(-Werror)
endif()
if(FWUAV_NATIVE)
  add_compile_options(-march=native)
endif()
if(FWUAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(Threads REQUIRED)
if(FWUAV_WITH_OPENBLAS)
  find_package(BLAS REQUIRED)
endif()
if(FWUAV_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

if(FWUAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  # GoogleTest's and GoogleMock's headers, precompiled once for every test file (each test reuses
  # this target's header): parsing them took 2.3 s of each of the 40 test files' compiles, twice
  # per test run (Release and the sanitizers). A test's flags are this target's (-O0, -fopenmp,
  # which every test gets: GCC drops a precompiled header built with another _OPENMP) plus its
  # libraries' include paths and its definitions, which leave the header valid (-Winvalid-pch
  # says otherwise).
  file(WRITE ${PROJECT_BINARY_DIR}/test_pch.cc "")
  add_library(fwuav_test_pch OBJECT ${PROJECT_BINARY_DIR}/test_pch.cc)
  target_compile_options(fwuav_test_pch PRIVATE -O0)
  target_link_libraries(fwuav_test_pch PRIVATE GTest::gtest GTest::gmock OpenMP::OpenMP_CXX)
  target_precompile_headers(fwuav_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h>)
endif()

# fwuav_test(name source... LIBS lib... [SECONDS release sanitizers]): one GoogleTest binary per test
# file, registered with CTest.
function(fwuav_test name)
  if(NOT FWUAV_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "LIBS;SECONDS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  # The test sources themselves at -O0 in every build (the libraries they test keep the build's
  # level): they are mostly GoogleTest templates and spend their run time in the libraries.
  # config_test.cc compiles in 13 s against 16 s at -O1 (Release), 20 s against 53 s under the
  # sanitizers (GCC 12); the Release tests ran in the same 42 s. The last -O on the command line
  # wins.
  target_compile_options(${name} PRIVATE -O0)
  target_precompile_headers(${name} REUSE_FROM fwuav_test_pch)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock
                                        OpenMP::OpenMP_CXX)
  target_compile_definitions(${name} PRIVATE FWUAV_BINARY="${PROJECT_BINARY_DIR}/src/cli/fwuav"
                                             FWUAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  # OpenMP threads sleep at barriers instead of spinning: ctest runs two tests at a time on
  # machines of two cores, where a spinning thread takes the other test's core (the ASan training
  # test: 52 s of CPU against 67 s, same results).
  set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
  # SECONDS release sanitizers: a long test's run time in each build (2 cores), which ctest reads
  # as its COST and starts the costliest tests first; in file order the longest came last and
  # ran alone (the sanitizer tests: 138 s for 230 s of CPU on 2 cores).
  if(T_SECONDS)
    list(GET T_SECONDS 0 cost)
    if(FWUAV_SANITIZE)
      list(GET T_SECONDS 1 cost)
    endif()
    set_tests_properties(${name} PROPERTIES COST ${cost})
  endif()
endfunction()

add_subdirectory(src)
if(FWUAV_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(FWUAV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
