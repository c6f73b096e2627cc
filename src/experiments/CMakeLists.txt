# experiments: episodes, simulate/train/evaluate runs, statistics and output files.
fwuav_layer(experiments
  SOURCES episode.cc output.cc simulate.cc stats.cc train.cc
  LINK fwuav_config OpenMP::OpenMP_CXX)

fwuav_test(experiments_stats_test stats_test.cc LIBS fwuav_experiments)
fwuav_test(experiments_property_test property_test.cc LIBS fwuav_experiments)
fwuav_test(experiments_numerical_guards_test numerical_guards_test.cc LIBS fwuav_experiments)

# `fwuav sweep`: the fleet sweep and its MPI ranks.
target_sources(fwuav_experiments PRIVATE sweep.cc distributed.cc)
target_link_libraries(fwuav_experiments PRIVATE tomlplusplus::tomlplusplus)
if(FWUAV_WITH_MPI)
  target_compile_definitions(fwuav_experiments PRIVATE FWUAV_WITH_MPI)
  target_link_libraries(fwuav_experiments PUBLIC MPI::MPI_CXX)
endif()
fwuav_test(experiments_sweep_test sweep_test.cc LIBS fwuav_experiments)
