# agents: the policy interface, the four heuristics and the multi-agent DDQN.
fwuav_layer(agents
  SOURCES ddqn_params.cc ddqn_policy.cc difference_reward.cc heuristics.cc n_step_queue.cc
          observer.cc oracle.cc
          oracle_transit.cc state_encoder.cc
  LINK fwuav_sim fwuav_nn)

fwuav_test(agents_heuristics_test heuristics_test.cc LIBS fwuav_agents)
fwuav_test(agents_state_encoder_test state_encoder_test.cc LIBS fwuav_agents)
fwuav_test(agents_ddqn_policy_test ddqn_policy_test.cc LIBS fwuav_agents)
fwuav_test(agents_ddqn_options_test ddqn_options_test.cc LIBS fwuav_agents)
fwuav_test(agents_oracle_test oracle_test.cc LIBS fwuav_agents SECONDS 4 63)
fwuav_test(agents_observer_test observer_test.cc LIBS fwuav_agents)
fwuav_test(agents_difference_reward_test difference_reward_test.cc LIBS fwuav_agents)
