#include "sim/mobility.h"

#include <cmath>

namespace fwuav {

void RandomWaypoint::Reset(const MobilityParams& params, double area_m, std::span<const double> x_m,
                           std::span<const double> y_m, std::uint64_t seed) {
  params_ = params;
  area_m_ = area_m;
  rng_.seed(seed);
  const std::size_t n = x_m.size();
  target_x_m_.resize(n);
  target_y_m_.resize(n);
  speed_mps_.resize(n);
  pause_left_s_.assign(n, 0.0);
  (void)y_m;
  for (std::size_t j = 0; j < n; ++j) Draw(j);
}

void RandomWaypoint::Draw(std::size_t j) {
  target_x_m_[j] = Uniform01(rng_) * area_m_;
  target_y_m_[j] = Uniform01(rng_) * area_m_;
  speed_mps_[j] =
      params_.speed_min_mps + Uniform01(rng_) * (params_.speed_max_mps - params_.speed_min_mps);
}

void RandomWaypoint::Advance(double dt_s, std::span<double> x_m, std::span<double> y_m) {
  for (std::size_t j = 0; j < x_m.size(); ++j) {
    double t = dt_s;  // time left in this step
    // A user may reach its waypoint, pause, and set off again within one step.
    for (int legs = 0; legs < 4 && t > 0.0; ++legs) {
      if (pause_left_s_[j] > 0.0) {
        const double p = std::min(pause_left_s_[j], t);
        pause_left_s_[j] -= p;
        t -= p;
        continue;
      }
      const double dx = target_x_m_[j] - x_m[j];
      const double dy = target_y_m_[j] - y_m[j];
      const double dist = std::hypot(dx, dy);
      const double reach = speed_mps_[j] * t;
      if (speed_mps_[j] <= 0.0) break;
      if (reach < dist) {
        x_m[j] += dx / dist * reach;
        y_m[j] += dy / dist * reach;
        break;
      }
      x_m[j] = target_x_m_[j];
      y_m[j] = target_y_m_[j];
      t -= dist / speed_mps_[j];
      pause_left_s_[j] = params_.pause_s;
      Draw(j);
    }
  }
}

}  // namespace fwuav
