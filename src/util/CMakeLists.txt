# util: what every layer may use: the seeded RNG, error classes, text and file helpers.
fwuav_layer(util SOURCES files.cc machine.cc text.cc ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc)
# The commit, looked up at every build (a target with no output always runs); the file changes,
# and the programs relink, only when the commit or its dirty flag does.
add_custom_target(fwuav_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc
  COMMENT "fwuav: the build's git commit"
  VERBATIM)
add_dependencies(fwuav_util fwuav_build_commit)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
get_directory_property(compile_options DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_OPTIONS)
string(JOIN " " compile_options ${compile_options})
set_source_files_properties(machine.cc PROPERTIES COMPILE_DEFINITIONS
  "FWUAV_VERSION=\"${PROJECT_VERSION}\";FWUAV_COMPILE_FLAGS=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}} ${compile_options}\"")

fwuav_test(util_rng_test rng_test.cc LIBS fwuav_util)
fwuav_test(util_text_test text_test.cc LIBS fwuav_util)
fwuav_test(util_machine_test machine_test.cc LIBS fwuav_util)
