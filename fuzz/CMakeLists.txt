# libFuzzer harnesses (clang only), built with -DFWUAV_BUILD_FUZZERS=ON in a build dir of their
# own, e.g.
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#     -DFWUAV_BUILD_FUZZERS=ON -DFWUAV_BUILD_TESTS=OFF -DFWUAV_BUILD_BENCH=OFF -DFWUAV_NATIVE=OFF
#   cmake --build build/fuzz --target fuzzers
# or just fuzz/run_fuzzers.sh SECONDS_EACH, which does both and then runs every target.
#
# Coverage instrumentation: the src/ libraries are compiled without it, so instead of linking
# them each harness compiles the library sources it exercises directly, with
# -fsanitize=fuzzer-no-link,address,undefined. toml++ is compiled header-only into config.cc
# (TOML_HEADER_ONLY=1) instead of linking the uninstrumented libtomlplusplus.so, so that the TOML
# parser itself is instrumented too; nlohmann::json is header-only anyway.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FWUAV_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "CC=clang CXX=clang++ in a separate build directory")
endif()

set(FWUAV_FUZZ_SANITIZERS address,undefined)
set(FWUAV_FUZZ_COMMON_FLAGS -g -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

# fwuav_fuzzer(name harness.cc SOURCES lib.cc... [TOML_HEADER_ONLY])
function(fwuav_fuzzer name harness)
  cmake_parse_arguments(F "TOML_HEADER_ONLY" "" "SOURCES" ${ARGN})
  set(lib_sources)
  foreach(src IN LISTS F_SOURCES)
    list(APPEND lib_sources ${PROJECT_SOURCE_DIR}/src/${src})
  endforeach()
  add_executable(${name} ${harness} ${lib_sources})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  if(F_TOML_HEADER_ONLY)
    # The include directory of toml++ without its imported target, which would add
    # -DTOML_HEADER_ONLY=0 and link the shared library.
    get_target_property(toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
    target_include_directories(${name} SYSTEM PRIVATE ${toml_includes})
    target_compile_definitions(${name} PRIVATE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=1)
    # Known dependency bug: toml++ <= 3.4 reaches __builtin_unreachable() in
    # impl::is_non_ascii_horizontal_whitespace() for most non-ASCII characters where the parser
    # looks for whitespace (U+00A1..U+0499, U+2D6E..U+3167, U+FBB6..U+FEFE; e.g. a file holding
    # just "\xc2\xa7"), upstream marzer/tomlplusplus#295, fixed by #305. The shipped library
    # (Debian's libtomlplusplus3 3.3.0, built by GCC) happens to return false there, i.e. reports
    # a normal parse error. UBSan's unreachable check is off for the toml++ TU (config.cc, which
    # itself has no unreachable point) so that fuzzing can go past it; turn it on with
    # -DFWUAV_FUZZ_TOML_UNREACHABLE_CHECK=ON once toml++ carries the fix.
    option(FWUAV_FUZZ_TOML_UNREACHABLE_CHECK "UBSan unreachable check in the toml++ parser" OFF)
    if(NOT FWUAV_FUZZ_TOML_UNREACHABLE_CHECK)
      set_source_files_properties(${PROJECT_SOURCE_DIR}/src/config/config.cc
                                  TARGET_DIRECTORY ${name}
                                  PROPERTIES COMPILE_OPTIONS -fno-sanitize=unreachable)
    endif()
  endif()
  # Everything is instrumented for coverage and sanitized; the harness itself is compiled with
  # -fsanitize=fuzzer and the program linked with it (libFuzzer's main).
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer-no-link,${FWUAV_FUZZ_SANITIZERS}
                                         ${FWUAV_FUZZ_COMMON_FLAGS})
  set_source_files_properties(${harness} PROPERTIES COMPILE_OPTIONS
                              "-fsanitize=fuzzer,${FWUAV_FUZZ_SANITIZERS}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${FWUAV_FUZZ_SANITIZERS})
  set_property(GLOBAL APPEND PROPERTY FWUAV_FUZZERS ${name})
endfunction()

fwuav_fuzzer(config_fuzzer config_fuzzer.cc
  SOURCES config/config.cc config/config_registry.cc
  TOML_HEADER_ONLY)
fwuav_fuzzer(scenario_fuzzer scenario_fuzzer.cc
  SOURCES sim/scenario.cc sim/trial.cc)
fwuav_fuzzer(checkpoint_fuzzer checkpoint_fuzzer.cc
  SOURCES nn/safetensors.cc)

get_property(fuzzers GLOBAL PROPERTY FWUAV_FUZZERS)
add_custom_target(fuzzers DEPENDS ${fuzzers})

# Writes the generated seeds (config TOML/JSON from ConfigToToml/ConfigToJson, checkpoints from
# SerializeSafetensors) into fuzz/corpus/; run by hand after a format change:
#   cmake --build build/fuzz --target fuzz_seed_gen && build/fuzz/fuzz/fuzz_seed_gen fuzz/corpus
add_executable(fuzz_seed_gen EXCLUDE_FROM_ALL seed_gen.cc
  ${PROJECT_SOURCE_DIR}/src/config/config.cc ${PROJECT_SOURCE_DIR}/src/config/config_registry.cc
  ${PROJECT_SOURCE_DIR}/src/nn/safetensors.cc)
target_include_directories(fuzz_seed_gen PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fuzz_seed_gen PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
