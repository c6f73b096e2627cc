#ifndef FWUAV_AGENTS_DDQN_PARAMS_H_
#define FWUAV_AGENTS_DDQN_PARAMS_H_

#include <string>
#include <vector>

#include "agents/action_encoding.h"
#include "nn/dqn_learner.h"

namespace fwuav {

// Order in which the agents decide within a timestep (config names "random", "fixed").
enum class DecisionOrder { kRandom, kFixed };

// What the neighbour-action slots of a state hold (config names "chosen", "none", "previous";
// TOML/JSON `true` and `false` are aliases of "chosen" and "none").
enum class Communication {
  kChosen,    // the actions neighbours already chose at this timestep (model.md §7); -1 if not yet
  kNone,      // always -1
  kPrevious,  // the neighbours' actions of the previous timestep (-1 at t = 1): simultaneous moves
};

// What an agent is rewarded (config names "local-change", "difference", "team").
enum class Reward {
  kLocalChange,  // the paper's (EEloc_i^{t+1} - EEloc_i^t) / EEloc_i^1 (model.md §7)
  kDifference,   // counterfactual: its own action at t vs keep, at t+1 (agents/difference_reward.h)
  kTeam,         // one team objective: (EE^{t+1} - EE^t) / EE^1 of the whole fleet, every agent
};

// How many updates a shared learner takes (config names "one", "per-agent"); needs
// shared_parameters (ValidateConfig refuses kPerAgent without).
enum class SharedUpdates {
  kOne,  // one gradient step per timestep, replay_capacity transitions (as model.md §7's agent)
  kPerAgent,  // U gradient steps per timestep, U x replay_capacity and U x warmup_transitions
};

// A member of DdqnParams for each row of nn/dqn_learner.h's hyperparameter table: the row's key,
// of its LearnerConfig member's type, with that member's default.
#define FWUAV_DDQN_MEMBER(key, field, limits, help) \
  decltype(LearnerConfig{}.field) key = LearnerDefaults().field;

// Multi-agent Dueling DQN settings (model.md §7). Defaults are the paper's / model.md's.
struct DdqnParams {
  // The learner's name: its strategy name in outputs and checkpoints ("ddqn" is the paper's).
  std::string name = "ddqn";
  // Network: the rows of FWUAV_NETWORK_HYPERPARAMETERS (nn/dqn_learner.h).
  FWUAV_NETWORK_HYPERPARAMETERS(FWUAV_DDQN_MEMBER)
  // State.
  int state_stack = 4;                                    // state vectors stacked into one input
  Communication communication = Communication::kChosen;   // neighbour-action slots
  DecisionOrder decision_order = DecisionOrder::kRandom;  // random permutation per timestep
  bool shared_parameters = false;                         // one network for all agents
  SharedUpdates shared_updates = SharedUpdates::kOne;     // with shared_parameters
  int action_repeat = 1;  // k: decide at t = 1, 1 + k, ...; hold the action in between
  // Learning: the rows of FWUAV_LEARNER_HYPERPARAMETERS (nn/dqn_learner.h), then the agents'.
  FWUAV_LEARNER_HYPERPARAMETERS(FWUAV_DDQN_MEMBER)
  Reward reward = Reward::kLocalChange;  // the paper's local change of EEloc
  int n_step = 1;  // n-step returns over n decisions, bootstrapped with gamma^n
  // Exploration.
  double epsilon_start = 1.0;
  double epsilon_decay = 0.99995;  // multiplied after every timestep
  double epsilon_min = 0.001;
  // State (continued).
  ActionEncoding action_encoding = ActionEncoding::kScalar;  // actions as a / 4 or one-hot
};

#undef FWUAV_DDQN_MEMBER

// The network and learning settings of `params`: every row of the hyperparameter table copied to
// its LearnerConfig member (the only mapping between the two), input_size = features per
// stacked state. The learner's discount is gamma^n_step (n-step returns bootstrap with gamma^n;
// exactly gamma for n = 1). shared_updates is applied by DdqnFleet, which knows U.
// Throws std::invalid_argument (naming the field) if they are not a valid LearnerConfig.
LearnerConfig LearnerConfigFromDdqnParams(const DdqnParams& params, int input_size = 64,
                                          int num_actions = 5);

}  // namespace fwuav

#endif  // FWUAV_AGENTS_DDQN_PARAMS_H_
