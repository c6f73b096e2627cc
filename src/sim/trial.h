#ifndef FWUAV_SIM_TRIAL_H_
#define FWUAV_SIM_TRIAL_H_

#include <cstdint>
#include <span>
#include <vector>

#include "sim/sim_params.h"
#include "util/rng.h"

namespace fwuav {

// One Monte-Carlo trial (model.md §1): the users, the UAVs' center-points, initial phases and
// initial orbit shapes, and each UAV's neighbour set. All strategies run on the same Trial.
// Positions in metres in [0, area_m]^2, structure of arrays.
struct Trial {
  double area_m = 0.0;  // side L of the square area
  std::vector<double> user_x_m, user_y_m;
  std::vector<double> center_x_m, center_y_m;
  std::vector<double> phase_rad;             // initial orbit phase per UAV
  std::vector<double> radius_m;              // initial orbit radius per UAV
  std::vector<double> height_m;              // initial height per UAV
  std::vector<std::vector<int>> neighbours;  // U_i: nearest center-points, closest first
  std::uint64_t mobility_seed = 0;           // seeds user movement when users are mobile
  std::uint64_t channel_seed = 0;  // keys the channel draws of channel.los = sampled (§11)

  int uavs() const { return static_cast<int>(center_x_m.size()); }
  int users() const { return static_cast<int>(user_x_m.size()); }
};

// Side of the square area for a fleet of U at UAV density lambda_uav: L = sqrt(U / lambda) [m].
double AreaSideM(int uavs, double uav_density_per_km2);

// K-means of the points with k clusters: k-means++ seeding, then Lloyd iterations until the
// assignment no longer changes or max_iterations. An empty cluster is re-seeded at the point
// farthest from its current center. Requires points >= k >= 1. Returns the k centers.
struct Centers {
  std::vector<double> x_m, y_m;
};
Centers KMeans(std::span<const double> x_m, std::span<const double> y_m, int k, int max_iterations,
               Rng& rng);

// For each center, the indices of the `count` nearest other centers (all others if fewer),
// closest first, ties broken by index.
std::vector<std::vector<int>> NearestNeighbours(std::span<const double> x_m,
                                                std::span<const double> y_m, int count);

// Thomas cluster users (trial.users = thomas, model.md §1) in the square [0, area_m]^2, into x_m
// and y_m (cleared first): parent centres ~ PPP of density cluster_density_per_km2 on the square
// widened by 3 sigma on every side (the parent count, then each parent's x, y), each parent with
// Poisson(user_density / cluster_density) daughters (drawn after its position) at the parent
// plus sigma N(0, 1) per axis (StandardNormalPair); daughters outside the square are dropped.
// The mean user density inside the square is user_density_per_km2 (up to the 3 sigma cut).
void DrawThomasUsers(double area_m, const TrialParams& trial_params, Rng& rng,
                     std::vector<double>& x_m, std::vector<double>& y_m);

// Draws a trial of U UAVs: the users (trial.users = ppp: N ~ Poisson(lambda_user L^2) users
// uniform in the square; thomas: DrawThomasUsers), redrawn while N < U (model.md §1 [decided]);
// K-means center-points; phases uniform in [0, 2 pi); r = r_min, h = initial height. Throws
// std::runtime_error after max_redraws.
Trial DrawTrial(int uavs, const TrialParams& trial_params, const FlightParams& flight, Rng& rng);

// Poisson(mean) variate by inversion in log space (means here are ~10^2..10^4); defined by this
// code rather than by the standard library, for reproducibility across toolchains.
std::int64_t PoissonVariate(double mean, Rng& rng);

}  // namespace fwuav

#endif  // FWUAV_SIM_TRIAL_H_
