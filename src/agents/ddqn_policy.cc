#include "agents/ddqn_policy.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "sim/kinematics.h"
#include "util/text.h"

namespace fwuav {

double NextEpsilon(double epsilon, const DdqnParams& params) {
  return std::max(params.epsilon_min, epsilon * params.epsilon_decay);
}

namespace {

bool PerAgentUpdates(const DdqnParams& params) {
  return params.shared_parameters && params.shared_updates == SharedUpdates::kPerAgent;
}

// With shared per-agent updates the one learner holds the replay (and warm-up) of `uavs`.
LearnerConfig LearnerConfigFor(const DdqnParams& params, int uavs) {
  LearnerConfig c = LearnerConfigFromDdqnParams(
      params, params.state_stack * StateFeatures(params.action_encoding), kNumActions);
  if (PerAgentUpdates(params)) {
    if (uavs < 1 || c.replay_capacity > std::numeric_limits<int>::max() / uavs) {
      throw std::invalid_argument("ddqn.shared_updates = per-agent: replay_capacity " +
                                  std::to_string(c.replay_capacity) + " x " + std::to_string(uavs) +
                                  " UAVs is too large");
    }
    c.replay_capacity *= uavs;
    c.warmup_transitions *= uavs;
  }
  return c;
}

// Doubles in checkpoint metadata as hexadecimal floating point: exact round trip.
std::string HexDouble(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

double ParseHexDouble(const std::string& s, const std::string& key) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0')
    throw FormatError("checkpoint: metadata " + key + " = '" + s + "' is not a number");
  return x;
}

std::int64_t ParseInt(const std::string& s, const std::string& key) {
  const std::optional<std::int64_t> v = ParseInteger<std::int64_t>(s);
  if (!v) throw FormatError("checkpoint: metadata " + key + " = '" + s + "' is not an integer");
  return *v;
}

}  // namespace

DdqnFleet::DdqnFleet(const DdqnParams& params, int uavs, std::uint64_t seed)
    : params_(params),
      uavs_(uavs),
      updates_per_timestep_(PerAgentUpdates(params) ? uavs : 1),
      epsilon_(params.epsilon_start) {
  if (params.shared_updates == SharedUpdates::kPerAgent && !params.shared_parameters) {
    throw std::invalid_argument(
        "ddqn.shared_updates = per-agent needs ddqn.shared_parameters = true");
  }
  const int count = params.shared_parameters ? 1 : uavs;
  for (int i = 0; i < count; ++i) {
    learners_.push_back(std::make_unique<DqnLearner>(
        LearnerConfigFor(params, uavs),
        DeriveSeed(seed, RngStream::kAgents, static_cast<std::uint64_t>(i))));
  }
}

std::vector<DqnLearner*> DdqnFleet::learners() {
  std::vector<DqnLearner*> out;
  for (auto& l : learners_) out.push_back(l.get());
  return out;
}

void DdqnFleet::Learn() {
  const std::vector<DqnLearner*> all = learners();
  for (int k = 0; k < updates_per_timestep_; ++k) LearnAll(all, threads);
}

void DdqnFleet::Save(TensorMap& out) const {
  for (std::size_t i = 0; i < learners_.size(); ++i) {
    learners_[i]->SaveTensors("agent" + std::to_string(i), out);
  }
  out.metadata["fleet.uavs"] = std::to_string(uavs_);
  out.metadata["fleet.learners"] = std::to_string(learners_.size());
  out.metadata["fleet.epsilon"] = HexDouble(epsilon_);
  out.metadata["fleet.timesteps"] = std::to_string(timesteps_);
}

void DdqnFleet::Load(const TensorMap& in) {
  const std::int64_t uavs = ParseInt(in.meta("fleet.uavs"), "fleet.uavs");
  if (uavs != uavs_) {
    throw FormatError("checkpoint: trained for " + std::to_string(uavs) + " UAVs, this fleet has " +
                      std::to_string(uavs_));
  }
  const std::int64_t count = ParseInt(in.meta("fleet.learners"), "fleet.learners");
  if (count != static_cast<std::int64_t>(learners_.size())) {
    throw FormatError("checkpoint: holds " + std::to_string(count) + " networks, expected " +
                      std::to_string(learners_.size()) + " (ddqn.shared_parameters differs?)");
  }
  const double epsilon = ParseHexDouble(in.meta("fleet.epsilon"), "fleet.epsilon");
  const std::int64_t timesteps = ParseInt(in.meta("fleet.timesteps"), "fleet.timesteps");
  if (!(epsilon >= 0.0 && epsilon <= 1.0) || timesteps < 0) {
    throw FormatError("checkpoint: fleet.epsilon or fleet.timesteps out of range");
  }
  // Load into copies first so that a failure leaves the fleet unchanged.
  std::vector<std::unique_ptr<DqnLearner>> loaded;
  for (std::size_t i = 0; i < learners_.size(); ++i) {
    loaded.push_back(std::make_unique<DqnLearner>(*learners_[i]));
    loaded.back()->LoadTensors("agent" + std::to_string(i), in);
  }
  learners_ = std::move(loaded);
  epsilon_ = epsilon;
  timesteps_ = timesteps;
}

DdqnPolicy::DdqnPolicy(DdqnFleet& fleet, Mode mode)
    : fleet_(fleet),
      mode_(mode),
      uavs_(fleet.uavs()),
      observer_(fleet.uavs(), fleet.params().state_stack, fleet.params().communication,
                fleet.params().decision_order, fleet.params().reward,
                fleet.params().action_encoding) {
  exploration_.resize(static_cast<std::size_t>(uavs_));
  const DdqnParams& p = fleet.params();
  if (p.action_repeat < 1) {
    throw std::invalid_argument("ddqn: action_repeat " + std::to_string(p.action_repeat) + " < 1");
  }
  pending_.assign(static_cast<std::size_t>(uavs_),
                  NStepQueue(p.n_step, p.discount, observer_.observation_size()));
  repeat_reward_.assign(static_cast<std::size_t>(uavs_), 0.0);
}

EpisodeStart DdqnPolicy::Start(const Trial& trial, std::uint64_t episode_seed) {
  if (trial.uavs() != uavs_) {
    throw std::invalid_argument("ddqn: the agents were made for " + std::to_string(uavs_) +
                                " UAVs, the trial has " + std::to_string(trial.uavs()));
  }
  // Exploration and decision order are seeded per episode, so that an episode's draws depend
  // only on the run seed and the episode index (and a resumed run repeats them exactly).
  for (int i = 0; i < uavs_; ++i) {
    exploration_[i].seed(
        DeriveSeed(episode_seed, RngStream::kAgents, static_cast<std::uint64_t>(i)));
  }
  observer_.Start(episode_seed);
  for (NStepQueue& q : pending_) q.Clear();
  repeat_rewards_ = 0;
  return {};
}

int DdqnPolicy::ChooseAction(int uav, std::span<const float> stacked) {
  if (mode_ == Mode::kTrain && Uniform01(exploration_[uav]) < fleet_.epsilon()) {
    return static_cast<int>(UniformIndex(exploration_[uav], kNumActions));
  }
  return fleet_.learner(uav).GreedyAction(stacked.data());
}

void DdqnPolicy::AddRewards() {
  // The first reward of a repeat is assigned, not added to 0: with action_repeat = 1 the
  // stored reward is rho itself, bit for bit.
  for (int i = 0; i < uavs_; ++i) {
    const double r = observer_.rewards()[i];
    repeat_reward_[i] = repeat_rewards_ == 0 ? r : repeat_reward_[i] + r;
  }
  ++repeat_rewards_;
}

void DdqnPolicy::CompleteDecision(int uav, std::span<const float> next_state) {
  NStepQueue& q = pending_[uav];
  if (q.Complete(repeat_reward_[uav])) {
    fleet_.learner(uav).Store(q.oldest_state(), q.oldest_action(),
                              static_cast<float>(q.oldest_return()), next_state);
    q.Pop();
  }
}

void DdqnPolicy::Act(const Environment& env, std::span<int> actions) {
  observer_.Measure(env);
  const bool train = mode_ == Mode::kTrain;
  const bool learning = train && env.t() > 1;
  if (learning) AddRewards();
  if ((env.t() - 1) % fleet_.params().action_repeat == 0) {
    observer_.BeginDecisions();
    for (int i : observer_.order()) {
      const std::span<const float> stacked = observer_.Observe(env, i);
      if (learning) CompleteDecision(i, stacked);
      const int action = ChooseAction(i, stacked);
      observer_.Choose(i, action);
      if (train) pending_[i].Push(stacked, action);
    }
    repeat_rewards_ = 0;
  } else {
    // Between decisions (ddqn.action_repeat): no order drawn, every agent holds its action.
    observer_.BeginFinal();
    for (int i = 0; i < uavs_; ++i) observer_.Choose(i, observer_.previous_action(i));
  }
  observer_.EndDecisions();
  for (int i = 0; i < uavs_; ++i) actions[i] = observer_.chosen()[i];
  if (train) {
    if (learning) fleet_.Learn();
    fleet_.set_epsilon(NextEpsilon(fleet_.epsilon(), fleet_.params()));
    fleet_.CountTimestep();
  }
}

void DdqnPolicy::Finish(const Environment& env) {
  observer_.Measure(env);
  if (mode_ != Mode::kTrain || env.t() < 2) return;
  AddRewards();
  observer_.BeginFinal();
  for (int i = 0; i < uavs_; ++i) {
    CompleteDecision(i, observer_.Observe(env, i));
    pending_[i].Clear();  // the last n - 1 decisions lack n successors: dropped
  }
  fleet_.Learn();
}

}  // namespace fwuav
