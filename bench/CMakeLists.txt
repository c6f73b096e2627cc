# One benchmark binary, fwuav_bench, from every bench/*_bench.cc.
file(GLOB FWUAV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
add_executable(fwuav_bench ${FWUAV_BENCH_SOURCES})
target_link_libraries(fwuav_bench PRIVATE fwuav_experiments benchmark::benchmark benchmark::benchmark_main)
# draws_bench.cc's baseline calls Random123's Philox itself (Debian's librandom123-dev).
target_include_directories(fwuav_bench SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})
