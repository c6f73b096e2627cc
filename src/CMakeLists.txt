# Layers, dependencies pointing one way:
# model (pure physics) <- sim (trials, environment) <- nn, agents <- config, experiments <- cli
add_subdirectory(model)
add_subdirectory(sim)
add_subdirectory(nn)
add_subdirectory(agents)
add_subdirectory(config)
add_subdirectory(experiments)
add_subdirectory(cli)
if(FWUAV_WITH_PYTHON)
  add_subdirectory(python)  # on top, like the CLI
endif()
