#ifndef FWUAV_AGENTS_POLICY_H_
#define FWUAV_AGENTS_POLICY_H_

#include <cstdint>
#include <span>
#include <string>

#include "sim/environment.h"
#include "sim/trial.h"

namespace fwuav {

// A flight strategy: chooses one action per UAV each timestep. Heuristics and the DDQN agents
// implement it; they see the world only through the Environment's read-only interface.
//
// The episode protocol, driven by RunEpisode (experiments/episode.h):
//   start = policy.Start(trial, episode_seed);  env.Reset(trial, start);
//   while (!env.done()) { policy.Act(env, actions); env.Step(actions); policy.Observe(env); }
//   policy.Finish(env);
class Policy {
 public:
  virtual ~Policy() = default;

  // The strategy's name as in the CLI and the CSV files (e.g. "min-radius").
  virtual std::string name() const = 0;

  // How the episode on `trial` starts for this strategy (airframe, initial radii). Called
  // before env.Reset; `episode_seed` seeds any randomness of the episode, so that a strategy's
  // draws on a trial do not depend on which other strategies ran.
  virtual EpisodeStart Start(const Trial& trial, std::uint64_t episode_seed) = 0;

  // Writes one action (0..4) per UAV for the current timestep t < T into `actions`.
  virtual void Act(const Environment& env, std::span<int> actions) = 0;

  // Called after every env.Step with the environment at the new timestep (learners store
  // transitions and train here).
  virtual void Observe(const Environment& /*env*/) {}

  // Called after the last measurement of the episode.
  virtual void Finish(const Environment& /*env*/) {}
};

}  // namespace fwuav

#endif  // FWUAV_AGENTS_POLICY_H_
