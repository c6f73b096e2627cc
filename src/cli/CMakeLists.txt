# cli: the fwuav program; every option is declared in main.cc.
add_executable(fwuav main.cc)
target_link_libraries(fwuav PRIVATE fwuav_experiments CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(fwuav PRIVATE FWUAV_VERSION="${PROJECT_VERSION}"
                                        FWUAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

fwuav_test(cli_e2e_test e2e_test.cc LIBS nlohmann_json::nlohmann_json)
if(TARGET cli_e2e_test)
  add_dependencies(cli_e2e_test fwuav)
endif()
fwuav_test(cli_train_e2e_test train_e2e_test.cc)
if(TARGET cli_train_e2e_test)
  add_dependencies(cli_train_e2e_test fwuav)
endif()
fwuav_test(cli_learning_test learning_test.cc)
if(TARGET cli_learning_test)
  add_dependencies(cli_learning_test fwuav)
  # Trains for real (~1 min): not repeated under the sanitizers.
  set_tests_properties(cli_learning_test PROPERTIES LABELS slow TIMEOUT 300)
endif()

# --- sweep (helper) ---
target_sources(fwuav PRIVATE sweep_command.cc)
fwuav_test(cli_sweep_e2e_test sweep_e2e_test.cc)
if(TARGET cli_sweep_e2e_test)
  add_dependencies(cli_sweep_e2e_test fwuav)
endif()
