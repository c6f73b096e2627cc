# Layers, dependencies pointing one way:
# model (pure physics) <- sim (trials, environment) <- nn, agents <- config, experiments <- cli
add_subdirectory(model)
add_subdirectory(sim)
if(NOT FWUAV_DEV_NO_NN)  # TEMP while nn is written
  add_subdirectory(nn)
endif()
add_subdirectory(agents)
add_subdirectory(config)
add_subdirectory(experiments)
add_subdirectory(cli)
