# Layers, each a library whose dependencies point one way (README, "Layers"):
#   util < model = nn < sim < agents < config < experiments < cli (and the Python extension)
# The build enforces the order: a layer's headers are reachable only through an include root
# of its own (build/include/<layer>/<layer> -> src/<layer>) that is PUBLIC on its target, so a
# file sees the headers of its own layer and of the layers its target links, and an include
# pointing up the order fails to compile. scripts/check_layers.py checks the same on the text.

# fwuav_layer(NAME SOURCES... [LINK libs...] [PRIVATE_LINK libs...]): library fwuav_NAME.
function(fwuav_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;LINK;PRIVATE_LINK" ${ARGN})
  set(root ${PROJECT_BINARY_DIR}/include/${name})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${name} SYMBOLIC)
  add_library(fwuav_${name} STATIC ${L_SOURCES})
  target_include_directories(fwuav_${name} PUBLIC ${root})
  target_link_libraries(fwuav_${name} PUBLIC ${L_LINK} PRIVATE ${L_PRIVATE_LINK})
endfunction()

add_subdirectory(util)
add_subdirectory(model)
add_subdirectory(nn)
add_subdirectory(sim)
add_subdirectory(agents)
add_subdirectory(config)
add_subdirectory(experiments)
add_subdirectory(cli)
if(FWUAV_WITH_PYTHON)
  add_subdirectory(python)  # on top, like the CLI
endif()
