#ifndef FWUAV_SIM_SIM_PARAMS_H_
#define FWUAV_SIM_SIM_PARAMS_H_

#include <string>

namespace fwuav {

// How the users of a trial are placed (model.md §1). "ppp" (default, the paper's): a homogeneous
// Poisson point process. "thomas" (beyond the paper): a Thomas cluster process of the same mean
// density, users gathered in hotspots around Poisson parent centres.
enum class UserModel { kPpp, kThomas };  // config names "ppp", "thomas"

// How a Monte-Carlo trial is drawn (model.md §1).
struct TrialParams {
  double uav_density_per_km2 = 0.2;    // lambda_uav: sets the area side L = sqrt(U / lambda_uav)
  double user_density_per_km2 = 10.0;  // lambda_user: PPP intensity of users
  int kmeans_max_iterations = 300;     // Lloyd iteration cap
  int neighbours = 6;                  // |U_i|: nearest center-points per UAV
  int max_redraws = 1000;              // redraws allowed when N < U before giving up
  UserModel users = UserModel::kPpp;   // user placement
  // Thomas users only: density lambda_parent of the hotspot centres [1/km^2] and the standard
  // deviation sigma of a user's offset from its centre, per axis [m].
  double cluster_density_per_km2 = 0.5;
  double cluster_sigma_m = 100.0;
};

// Kinematics and episode timing (model.md §2).
struct FlightParams {
  double timestep_s = 2.0;          // tau [s]
  int steps = 250;                  // T: measured timesteps per episode
  double radius_min_m = 50.0;       // r_min [m]
  double radius_max_m = 1000.0;     // r_max [m]
  double height_min_m = 20.0;       // h_min [m]
  double height_max_m = 300.0;      // h_max [m]
  double radius_step_m = 10.0;      // r_inc [m]
  double height_step_m = 5.0;       // h_inc [m]
  double initial_height_m = 100.0;  // h at t = 1 [m]
};

// Ground-user mobility (beyond the paper, which has static users). "static" (default) keeps users
// where the PPP put them; "random-waypoint" moves each user toward a waypoint drawn uniformly in
// the area at a speed drawn uniformly in [speed_min, speed_max], pauses there, then draws the
// next. Users re-associate every timestep; center-points stay those of the initial positions.
enum class MobilityModel { kStatic, kRandomWaypoint };  // config names "static", "random-waypoint"

struct MobilityParams {
  MobilityModel model = MobilityModel::kStatic;
  double speed_min_mps = 1.0;  // slowest user speed [m/s] (pedestrian ~1-2, vehicle ~10-20)
  double speed_max_mps = 2.0;  // fastest user speed [m/s]
  double pause_s = 0.0;        // pause at each waypoint [s]
};

}  // namespace fwuav

#endif  // FWUAV_SIM_SIM_PARAMS_H_
