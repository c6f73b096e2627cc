// The channel step, SPEC §3, vectorised over users.
//
// This translation unit alone is compiled with -ffast-math -fopenmp-simd (see CMakeLists.txt):
// glibc declares its SIMD math (libmvec: atan, exp, log) only under -ffast-math, and that turns
// ~34 M scalar link evaluations per second into ~270 M on this machine (../PERF.md). Inputs are
// validated before they reach this file (fast-math may assume no NaN/Inf), and the results are
// tested against the scalar reference ReceivedPowerW in channel_test.cc.
//
// Per link i -> j, with d^2 = dx^2 + dy^2:
//   theta_deg = atan(d / h) * 180/pi
//   gain_db   = -min(floor, slope * (theta_deg / eta)^2)
//   S         = p c * 10^(gain_db/10) * (d^2 + h^2)^(-alpha/2)
//             = p c * exp(gain_db * ln(10)/10 - alpha/2 * ln(d^2 + h^2))
// so one atan, one exp and one log per link.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/antenna.h"
#include "model/channel.h"

namespace fwuav {

void ChannelStep(const ChannelParams& params, double timestep_s, std::span<const double> user_x_m,
                 std::span<const double> user_y_m, std::span<const double> uav_x_m,
                 std::span<const double> uav_y_m, std::span<const double> uav_height_m,
                 LinkWorkspace& workspace, std::span<double> throughput_bits,
                 std::span<std::int32_t> users_served) {
  const std::size_t n = user_x_m.size();
  const std::size_t u = uav_x_m.size();
  if (workspace.best_w.size() < n) workspace.Resize(n);
  double* __restrict best = workspace.best_w.data();
  double* __restrict total = workspace.total_w.data();
  double* __restrict bits = workspace.bits.data();
  std::int32_t* __restrict serving = workspace.serving.data();
  const double* __restrict ux = user_x_m.data();
  const double* __restrict uy = user_y_m.data();

  const double pc = params.tx_power_w * LinearFromDb(params.near_field_loss_db);
  const double rad_to_scaled = (180.0 / std::numbers::pi) / params.beamwidth_deg;
  const double slope_db = params.gain_slope_db;
  const double floor_db = params.gain_floor_db;
  const double db_to_ln = std::numbers::ln10 / 10.0;
  const double half_alpha = params.pathloss_exponent / 2.0;

#pragma omp simd
  for (std::size_t j = 0; j < n; ++j) {
    best[j] = -1.0;
    total[j] = 0.0;
    serving[j] = 0;
  }
  for (std::size_t i = 0; i < u; ++i) {
    const double px = uav_x_m[i];
    const double py = uav_y_m[i];
    const double h = uav_height_m[i];
    const double inv_h = 1.0 / h;
    const double h2 = h * h;
    const auto index = static_cast<std::int32_t>(i);
#pragma omp simd
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = ux[j] - px;
      const double dy = uy[j] - py;
      const double d2 = dx * dx + dy * dy;
      const double x = std::atan(std::sqrt(d2) * inv_h) * rad_to_scaled;
      const double gain_db = -std::min(floor_db, slope_db * x * x);
      const double s = pc * std::exp(gain_db * db_to_ln - half_alpha * std::log(d2 + h2));
      total[j] += s;
      const bool stronger = s > best[j];
      best[j] = stronger ? s : best[j];
      serving[j] = stronger ? index : serving[j];
    }
  }
  const double noise = params.noise_power_w;
  const double bits_per_log2 = timestep_s * params.bandwidth_hz;
#pragma omp simd
  for (std::size_t j = 0; j < n; ++j) {
    const double sinr = best[j] / (total[j] - best[j] + noise);
    bits[j] = bits_per_log2 * std::log2(1.0 + sinr);
  }
  std::fill(throughput_bits.begin(), throughput_bits.end(), 0.0);
  std::fill(users_served.begin(), users_served.end(), 0);
  for (std::size_t j = 0; j < n; ++j) {
    throughput_bits[serving[j]] += bits[j];
    ++users_served[serving[j]];
  }
}

}  // namespace fwuav
