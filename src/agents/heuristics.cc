#include "agents/heuristics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/kinematics.h"

namespace fwuav {

namespace {
void KeepAll(std::span<int> actions) { std::fill(actions.begin(), actions.end(), kKeep); }
}  // namespace

EpisodeStart MinRadiusPolicy::Start(const Trial&, std::uint64_t) { return {}; }
void MinRadiusPolicy::Act(const Environment&, std::span<int> actions) { KeepAll(actions); }

EpisodeStart HoverPolicy::Start(const Trial&, std::uint64_t) {
  return {Airframe::kQuadcopter, {}, {}};
}
void HoverPolicy::Act(const Environment&, std::span<int> actions) { KeepAll(actions); }

EpisodeStart RandomWalkPolicy::Start(const Trial&, std::uint64_t episode_seed) {
  rng_.seed(DeriveSeed(episode_seed, RngStream::kRandomWalk, 0));
  return {};
}

void RandomWalkPolicy::Act(const Environment& env, std::span<int> actions) {
  for (int i = 0; i < env.uavs(); ++i) {
    const OrbitShape shape{env.radius_m()[i], env.height_m()[i]};
    int valid[kNumActions];
    int count = 0;
    for (int a = 0; a < kNumActions; ++a) {
      if (ActionStaysInBounds(shape, a, flight_)) valid[count++] = a;
    }
    actions[i] = valid[UniformIndex(rng_, count)];
  }
}

double EnergySavingRadiusM(const Trial& trial, const FlightParams& flight) {
  const int u = trial.uavs();
  if (u < 2) return flight.radius_max_m;
  double min_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < u; ++i) {
    for (int k = i + 1; k < u; ++k) {
      min_d = std::min(min_d, std::hypot(trial.center_x_m[i] - trial.center_x_m[k],
                                         trial.center_y_m[i] - trial.center_y_m[k]));
    }
  }
  return std::clamp(0.5 * min_d, flight.radius_min_m, flight.radius_max_m);
}

EpisodeStart EnergySavingPolicy::Start(const Trial& trial, std::uint64_t) {
  return {Airframe::kFixedWing,
          std::vector<double>(trial.uavs(), EnergySavingRadiusM(trial, flight_)),
          {}};
}
void EnergySavingPolicy::Act(const Environment&, std::span<int> actions) { KeepAll(actions); }

const std::vector<std::string>& HeuristicNames() {
  static const std::vector<std::string> names = {"min-radius", "hover", "random-walk",
                                                 "energy-saving"};
  return names;
}

std::unique_ptr<Policy> MakeHeuristic(const std::string& name, const FlightParams& flight) {
  if (name == "min-radius") return std::make_unique<MinRadiusPolicy>();
  if (name == "hover") return std::make_unique<HoverPolicy>();
  if (name == "random-walk") return std::make_unique<RandomWalkPolicy>(flight);
  if (name == "energy-saving") return std::make_unique<EnergySavingPolicy>(flight);
  return nullptr;
}

}  // namespace fwuav
