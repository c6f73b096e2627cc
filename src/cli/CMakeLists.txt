# cli: the fwuav program; main.cc sets it up, each command is declared in its *_command.cc.
set(root ${PROJECT_BINARY_DIR}/include/cli)
file(MAKE_DIRECTORY ${root})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/cli SYMBOLIC)
add_executable(fwuav main.cc common_options.cc config_command.cc report_command.cc
                     simulate_command.cc sweep_command.cc train_command.cc)
target_include_directories(fwuav PRIVATE ${root})
# One translation unit for the seven files (CMake's unity build): Debian's CLI11 (2.1, header-only)
# emits its own ~1.2 MB of code (the formatter's, the validators' and the config parser's virtual
# functions) into every file that includes it: 6.9 s of a -O3 compile and 13.5 s under the
# sanitizers, per file. Once instead of seven times saves about a minute of CPU per build.
set_target_properties(fwuav PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_link_libraries(fwuav PRIVATE fwuav_sweep CLI11::CLI11 nlohmann_json::nlohmann_json)
# `fwuav report` runs `PYTHON -m fwuav.report`: an installed program (the wheel's) the interpreter
# beside it in bin/, a build-tree one FWUAV_REPORT_PYTHON, with the build's Python package first on
# PYTHONPATH when FWUAV_WITH_PYTHON builds one (src/cli/report_command.cc).
if(NOT FWUAV_REPORT_PYTHON)
  if(Python_EXECUTABLE)
    set(report_python_default ${Python_EXECUTABLE})
  else()
    find_program(report_python_default NAMES python3 python)
  endif()
  set(FWUAV_REPORT_PYTHON ${report_python_default} CACHE FILEPATH
      "Interpreter of a build-tree `fwuav report` (one with the fwuav package and matplotlib)")
endif()
set(report_path "")
if(FWUAV_WITH_PYTHON)
  set(report_path ${PROJECT_BINARY_DIR}/python)
endif()
set(installed 0)
if(FWUAV_PYTHON_INSTALL)
  set(installed 1)
endif()
# For report_command.cc, on the whole target: CMake leaves a file with definitions of its own out of
# the unity build above.
target_compile_definitions(fwuav PRIVATE FWUAV_REPORT_PYTHON="${FWUAV_REPORT_PYTHON}"
                                         FWUAV_REPORT_PYTHONPATH="${report_path}"
                                         FWUAV_INSTALLED=${installed})

# The end-to-end tests run the binary; they share cli/test_util.h and link no layer.
fwuav_test(cli_e2e_test e2e_test.cc LIBS nlohmann_json::nlohmann_json)
fwuav_test(cli_train_e2e_test train_e2e_test.cc SECONDS 4 53)
# Trains for real (~1 min): not built under the sanitizers, where it would never run.
if(NOT FWUAV_SANITIZE)
  fwuav_test(cli_learning_test learning_test.cc SECONDS 26 0)
endif()
fwuav_test(cli_sweep_e2e_test sweep_e2e_test.cc SECONDS 10 62)
fwuav_test(cli_world_e2e_test world_e2e_test.cc LIBS nlohmann_json::nlohmann_json SECONDS 2 18)
if(FWUAV_BUILD_TESTS)
  foreach(t cli_e2e_test cli_train_e2e_test cli_learning_test cli_sweep_e2e_test
            cli_world_e2e_test)
    if(TARGET ${t})
      add_dependencies(${t} fwuav)
      target_include_directories(${t} PRIVATE ${root})
    endif()
  endforeach()
  if(TARGET cli_learning_test)
    set_tests_properties(cli_learning_test PROPERTIES LABELS slow TIMEOUT 300)
  endif()
endif()
