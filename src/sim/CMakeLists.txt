# sim: trials (PPP users, K-means, neighbours), scenario files, the multi-agent environment.
add_library(fwuav_sim STATIC environment.cc kinematics.cc mobility.cc scenario.cc trial.cc)
target_include_directories(fwuav_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fwuav_sim PUBLIC fwuav_model PRIVATE nlohmann_json::nlohmann_json)

fwuav_test(sim_kinematics_test kinematics_test.cc LIBS fwuav_sim)
fwuav_test(sim_trial_test trial_test.cc LIBS fwuav_sim)
fwuav_test(sim_scenario_test scenario_test.cc LIBS fwuav_sim)
fwuav_test(sim_environment_test environment_test.cc LIBS fwuav_sim)
fwuav_test(sim_mobility_test mobility_test.cc LIBS fwuav_sim)
