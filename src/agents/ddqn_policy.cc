#include "agents/ddqn_policy.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "sim/kinematics.h"
#include "util/text.h"

namespace fwuav {

double NextEpsilon(double epsilon, const DdqnParams& params) {
  return std::max(params.epsilon_min, epsilon * params.epsilon_decay);
}

namespace {

LearnerConfig LearnerConfigFor(const DdqnParams& params) {
  return LearnerConfigFromDdqnParams(
      params, params.state_stack * StateFeatures(params.action_encoding), kNumActions);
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
    : params_(params), uavs_(uavs), epsilon_(params.epsilon_start) {
  const int count = params.shared_parameters ? 1 : uavs;
  for (int i = 0; i < count; ++i) {
    learners_.push_back(std::make_unique<DqnLearner>(
        LearnerConfigFor(params),
        DeriveSeed(seed, RngStream::kAgents, static_cast<std::uint64_t>(i))));
  }
}

std::vector<DqnLearner*> DdqnFleet::learners() {
  std::vector<DqnLearner*> out;
  for (auto& l : learners_) out.push_back(l.get());
  return out;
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
  previous_stacked_.assign(static_cast<std::size_t>(uavs_),
                           std::vector<float>(observer_.observation_size()));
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
  return {};
}

int DdqnPolicy::ChooseAction(int uav, std::span<const float> stacked) {
  if (mode_ == Mode::kTrain && Uniform01(exploration_[uav]) < fleet_.epsilon()) {
    return static_cast<int>(UniformIndex(exploration_[uav], kNumActions));
  }
  return fleet_.learner(uav).GreedyAction(stacked.data());
}

void DdqnPolicy::StoreAndLearn(int uav) {
  fleet_.learner(uav).Store(previous_stacked_[uav], observer_.previous_action(uav),
                            static_cast<float>(observer_.rewards()[uav]), observer_.stack(uav));
}

void DdqnPolicy::Act(const Environment& env, std::span<int> actions) {
  observer_.Measure(env);
  const bool learning = mode_ == Mode::kTrain && env.t() > 1;
  observer_.BeginDecisions();
  for (int i : observer_.order()) {
    const std::span<const float> stacked = observer_.Observe(env, i);
    if (learning) StoreAndLearn(i);
    observer_.Choose(i, ChooseAction(i, stacked));
  }
  observer_.EndDecisions();
  for (int i = 0; i < uavs_; ++i) {
    actions[i] = observer_.chosen()[i];
    const std::span<const float> stacked = observer_.stack(i);
    std::copy(stacked.begin(), stacked.end(), previous_stacked_[i].begin());
  }
  if (mode_ == Mode::kTrain) {
    if (learning) LearnAll(fleet_.learners(), fleet_.threads);
    fleet_.set_epsilon(NextEpsilon(fleet_.epsilon(), fleet_.params()));
    fleet_.CountTimestep();
  }
}

void DdqnPolicy::Finish(const Environment& env) {
  observer_.Measure(env);
  if (mode_ != Mode::kTrain || env.t() < 2) return;
  observer_.BeginFinal();
  for (int i = 0; i < uavs_; ++i) {
    observer_.Observe(env, i);
    StoreAndLearn(i);
  }
  LearnAll(fleet_.learners(), fleet_.threads);
}

}  // namespace fwuav
