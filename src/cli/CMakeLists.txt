# cli: the fwuav program; main.cc sets it up, each command is declared in its *_command.cc.
set(root ${PROJECT_BINARY_DIR}/include/cli)
file(MAKE_DIRECTORY ${root})
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/cli SYMBOLIC)
add_executable(fwuav main.cc common_options.cc config_command.cc report_command.cc
                     simulate_command.cc sweep_command.cc train_command.cc)
target_include_directories(fwuav PRIVATE ${root})
target_link_libraries(fwuav PRIVATE fwuav_sweep CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(fwuav PRIVATE FWUAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The end-to-end tests run the binary; they share cli/test_util.h and link no layer.
fwuav_test(cli_e2e_test e2e_test.cc LIBS nlohmann_json::nlohmann_json)
fwuav_test(cli_train_e2e_test train_e2e_test.cc)
fwuav_test(cli_learning_test learning_test.cc)
fwuav_test(cli_sweep_e2e_test sweep_e2e_test.cc)
if(FWUAV_BUILD_TESTS)
  foreach(t cli_e2e_test cli_train_e2e_test cli_learning_test cli_sweep_e2e_test)
    add_dependencies(${t} fwuav)
    target_include_directories(${t} PRIVATE ${root})
  endforeach()
  # Trains for real (~1 min): not repeated under the sanitizers.
  set_tests_properties(cli_learning_test PROPERTIES LABELS slow TIMEOUT 300)
endif()
