#ifndef FWUAV_SIM_MOBILITY_H_
#define FWUAV_SIM_MOBILITY_H_

#include <cstdint>
#include <span>
#include <vector>

#include "sim/sim_params.h"
#include "util/rng.h"

namespace fwuav {

// Random-waypoint mobility of ground users (MobilityParams). Each user walks in a straight line
// toward its waypoint at its own speed, pauses there for pause_s, then draws a new waypoint
// uniformly in [0, area]^2 and a new speed uniformly in [speed_min, speed_max]. Positions stay in
// the (convex) area. Owns its generator; allocation-free after Reset.
class RandomWaypoint {
 public:
  // Draws every user's first waypoint and speed.
  void Reset(const MobilityParams& params, double area_m, std::span<const double> x_m,
             std::span<const double> y_m, std::uint64_t seed);

  // Moves every user by one timestep of `dt_s` seconds.
  void Advance(double dt_s, std::span<double> x_m, std::span<double> y_m);

 private:
  void Draw(std::size_t j);

  MobilityParams params_;
  double area_m_ = 0.0;
  Rng rng_;
  std::vector<double> target_x_m_, target_y_m_, speed_mps_, pause_left_s_;
};

}  // namespace fwuav

#endif  // FWUAV_SIM_MOBILITY_H_
