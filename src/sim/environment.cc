#include "sim/environment.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "model/energy.h"
#include "sim/kinematics.h"

namespace fwuav {

Environment::Environment(const WorldParams& params)
    : params_(params), hover_power_w_(HoverPowerW(params.hover)) {}

namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("trial: " + what);
}

}  // namespace

void Environment::Reset(const Trial& trial, const EpisodeStart& start) {
  const auto u = static_cast<std::size_t>(trial.uavs());
  const auto n = static_cast<std::size_t>(trial.users());
  const FlightParams& f = params_.flight;
  Require(u >= 1, "no UAVs");
  Require(n >= 1, "no users");
  Require(trial.user_y_m.size() == n, "user_x_m and user_y_m differ in size");
  Require(trial.center_y_m.size() == u && trial.phase_rad.size() == u &&
              trial.radius_m.size() == u && trial.height_m.size() == u &&
              trial.neighbours.size() == u,
          "per-UAV arrays differ in size");
  Require(start.radius_m.empty() || start.radius_m.size() == u, "start radii differ in size");
  Require(start.height_m.empty() || start.height_m.size() == u, "start heights differ in size");
  for (std::size_t i = 0; i < u; ++i) {
    Require(std::isfinite(trial.center_x_m[i]) && std::isfinite(trial.center_y_m[i]) &&
                std::isfinite(trial.phase_rad[i]),
            "non-finite center or phase of UAV " + std::to_string(i));
    const double h = start.height_m.empty() ? trial.height_m[i] : start.height_m[i];
    Require(h >= f.height_min_m && h <= f.height_max_m,
            "height of UAV " + std::to_string(i) + " = " + std::to_string(h) +
                " outside [height_min_m, height_max_m]");
    const double r = start.radius_m.empty() ? trial.radius_m[i] : start.radius_m[i];
    Require(r >= f.radius_min_m && r <= f.radius_max_m,
            "radius of UAV " + std::to_string(i) + " = " + std::to_string(r) +
                " outside [radius_min_m, radius_max_m]");
  }
  for (std::size_t j = 0; j < n; ++j) {
    Require(std::isfinite(trial.user_x_m[j]) && std::isfinite(trial.user_y_m[j]),
            "non-finite position of user " + std::to_string(j));
  }

  trial_ = trial;
  params_.channel.channel_seed = trial.channel_seed;  // the key of channel.los = sampled
  airframe_ = start.airframe;
  user_x_m_ = trial.user_x_m;
  user_y_m_ = trial.user_y_m;
  x_m_.resize(u);
  y_m_.resize(u);
  radius_m_ = start.radius_m.empty() ? trial.radius_m : start.radius_m;
  height_m_ = start.height_m.empty() ? trial.height_m : start.height_m;
  speed_mps_.resize(u);
  phase_rad_ = trial.phase_rad;
  throughput_bits_.resize(u);
  energy_j_.resize(u);
  users_served_.resize(u);
  links_.Resize(n);
  total_throughput_bits_ = 0.0;
  total_energy_j_ = 0.0;
  mobile_ = params_.mobility.model == MobilityModel::kRandomWaypoint;
  if (mobile_) {
    mobility_.Reset(params_.mobility, trial.area_m, user_x_m_, user_y_m_, trial.mobility_seed);
  }
  if (airframe_ == Airframe::kQuadcopter) {
    std::fill(radius_m_.begin(), radius_m_.end(), 0.0);
    std::fill(speed_mps_.begin(), speed_mps_.end(), 0.0);
  } else {
    for (std::size_t i = 0; i < u; ++i) {
      speed_mps_[i] = OptimalSpeedMps(radius_m_[i], params_.fixed_wing);
    }
  }
  t_ = 1;
  Measure();
}

void Environment::Step(std::span<const int> actions) {
  if (done()) throw std::logic_error("Environment::Step after the last timestep");
  if (actions.size() != static_cast<std::size_t>(uavs())) {
    throw std::invalid_argument("Environment::Step: one action per UAV expected");
  }
  if (airframe_ == Airframe::kFixedWing) {
    const FlightParams& f = params_.flight;
    for (int i = 0; i < uavs(); ++i) {
      const OrbitShape shape = ApplyAction({radius_m_[i], height_m_[i]}, actions[i], f);
      if (shape.radius_m != radius_m_[i]) {
        speed_mps_[i] = OptimalSpeedMps(shape.radius_m, params_.fixed_wing);
      }
      radius_m_[i] = shape.radius_m;
      height_m_[i] = shape.height_m;
      phase_rad_[i] =
          std::fmod(phase_rad_[i] + PhaseAdvanceRad(radius_m_[i], speed_mps_[i], f.timestep_s),
                    2.0 * std::numbers::pi);
    }
  }
  if (mobile_) mobility_.Advance(params_.flight.timestep_s, user_x_m_, user_y_m_);
  ++t_;
  Measure();
}

void Environment::Measure() {
  const double tau = params_.flight.timestep_s;
  for (int i = 0; i < uavs(); ++i) {
    x_m_[i] = trial_.center_x_m[i] + radius_m_[i] * std::cos(phase_rad_[i]);
    y_m_[i] = trial_.center_y_m[i] + radius_m_[i] * std::sin(phase_rad_[i]);
    energy_j_[i] = tau * (airframe_ == Airframe::kQuadcopter
                              ? hover_power_w_
                              : FixedWingPowerW(radius_m_[i], speed_mps_[i], params_.fixed_wing));
  }
  ChannelStep(params_.channel, tau, user_x_m_, user_y_m_, x_m_, y_m_, height_m_, links_,
              throughput_bits_, users_served_);
  for (int i = 0; i < uavs(); ++i) {
    total_throughput_bits_ += throughput_bits_[i];
    total_energy_j_ += energy_j_[i];
  }
}

}  // namespace fwuav
