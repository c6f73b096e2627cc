# experiments: episodes, simulate/train/evaluate runs, statistics and output files. No MPI:
# the Python extension links this library.
fwuav_layer(experiments
  SOURCES episode.cc output.cc simulate.cc stats.cc train.cc
  LINK fwuav_config OpenMP::OpenMP_CXX)

fwuav_test(experiments_stats_test stats_test.cc LIBS fwuav_experiments)
fwuav_test(experiments_property_test property_test.cc LIBS fwuav_experiments)
fwuav_test(experiments_numerical_guards_test numerical_guards_test.cc LIBS fwuav_experiments)

# fwuav_sweep: `fwuav sweep`, the fleet sweep and its MPI ranks (sweep.h). Its headers are in
# this folder, under the experiments include root; only the fwuav program and the sweep test
# link it, and MPI stays private to it.
add_library(fwuav_sweep STATIC sweep_plan.cc sweep_results.cc sweep.cc distributed.cc)
target_link_libraries(fwuav_sweep PUBLIC fwuav_experiments)
if(FWUAV_WITH_MPI)
  target_compile_definitions(fwuav_sweep PRIVATE FWUAV_WITH_MPI)
  target_link_libraries(fwuav_sweep PRIVATE MPI::MPI_CXX)
endif()
fwuav_test(experiments_sweep_test sweep_test.cc LIBS fwuav_sweep SECONDS 2 13)
