# sim: trials (PPP users, K-means, neighbours), scenario files, the multi-agent environment.
fwuav_layer(sim
  SOURCES environment.cc kinematics.cc mobility.cc scenario.cc trial.cc
  LINK fwuav_model fwuav_util PRIVATE_LINK nlohmann_json::nlohmann_json)

fwuav_test(sim_kinematics_test kinematics_test.cc LIBS fwuav_sim)
fwuav_test(sim_trial_test trial_test.cc LIBS fwuav_sim)
fwuav_test(sim_scenario_test scenario_test.cc LIBS fwuav_sim)
fwuav_test(sim_environment_test environment_test.cc LIBS fwuav_sim)
fwuav_test(sim_mobility_test mobility_test.cc LIBS fwuav_sim)
