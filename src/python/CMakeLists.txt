# python: the pybind11 extension fwuav._core and the pure-Python package around it, both written
# to ${PROJECT_BINARY_DIR}/python/fwuav/ (PYTHONPATH=build/release/python).
# The interpreter: -DPython_EXECUTABLE=... (the release preset says /usr/bin/python3, whose numpy
# and torch are the Debian packages).
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# The experiments code the extension needs (trials of the CLI, checkpoints), compiled here without
# the MPI sweep: fwuav_experiments links MPI while it holds sweep.cc and distributed.cc.
# TODO(lead): link fwuav_experiments instead once it is MPI-free.
set(FWUAV_EXP ${PROJECT_SOURCE_DIR}/src/experiments)
add_library(fwuav_py_experiments STATIC ${FWUAV_EXP}/episode.cc ${FWUAV_EXP}/output.cc
                                        ${FWUAV_EXP}/simulate.cc ${FWUAV_EXP}/stats.cc
                                        ${FWUAV_EXP}/train.cc)
target_include_directories(fwuav_py_experiments PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fwuav_py_experiments PUBLIC fwuav_agents fwuav_config OpenMP::OpenMP_CXX)

pybind11_add_module(_core module.cc session.cc vector_session.cc)
target_link_libraries(_core PRIVATE fwuav_py_experiments Threads::Threads)
target_compile_definitions(_core PRIVATE FWUAV_VERSION="${PROJECT_VERSION}")
set(FWUAV_PY_OUT ${PROJECT_BINARY_DIR}/python/fwuav)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FWUAV_PY_OUT})

# Copy python/fwuav/*.py (every module, also those other engineers add) at build time.
file(GLOB FWUAV_PY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/fwuav/*.py)
set(FWUAV_PY_COPIES "")
foreach(source IN LISTS FWUAV_PY_SOURCES)
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${FWUAV_PY_OUT}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${FWUAV_PY_OUT}/${name}
                     DEPENDS ${source})
  list(APPEND FWUAV_PY_COPIES ${FWUAV_PY_OUT}/${name})
endforeach()
add_custom_target(fwuav_python ALL DEPENDS ${FWUAV_PY_COPIES} _core)
