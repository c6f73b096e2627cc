# util: what every layer may use: the seeded RNG, error classes, text and file helpers.
fwuav_layer(util SOURCES files.cc machine.cc text.cc)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
get_directory_property(compile_options DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_OPTIONS)
string(JOIN " " compile_options ${compile_options})
set_source_files_properties(machine.cc PROPERTIES COMPILE_DEFINITIONS
  "FWUAV_VERSION=\"${PROJECT_VERSION}\";FWUAV_COMPILE_FLAGS=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}} ${compile_options}\"")

fwuav_test(util_rng_test rng_test.cc LIBS fwuav_util)
fwuav_test(util_text_test text_test.cc LIBS fwuav_util)
