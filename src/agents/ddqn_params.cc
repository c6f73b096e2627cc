#include "agents/ddqn_params.h"

namespace fwuav {

LearnerConfig LearnerConfigFromDdqnParams(const DdqnParams& p, int input_size, int num_actions) {
  LearnerConfig c;
  c.shape.input_size = input_size;
  c.shape.trunk = p.trunk_layers;
  c.shape.value = p.value_layers;
  c.shape.advantage = p.advantage_layers;
  c.shape.num_actions = num_actions;
  c.shape.relu_stream_outputs = p.relu_stream_outputs;
  c.adam = {p.learning_rate, p.adam_beta1, p.adam_beta2, p.adam_epsilon};
  double bootstrap = p.discount;  // gamma^n by repeated multiplication: gamma itself for n = 1
  for (int k = 1; k < p.n_step; ++k) bootstrap *= p.discount;
  c.discount = bootstrap;
  c.batch_size = p.batch_size;
  c.replay_capacity = p.replay_capacity;
  c.warmup_transitions = p.warmup_transitions;
  c.target_period = p.target_period;
  c.target_tau = p.target_tau;
  c.loss = p.loss;
  c.huber_delta = p.huber_delta;
  c.Validate();
  return c;
}

}  // namespace fwuav
