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

namespace {

// The per-link constants of the formula above.
struct LinkConstants {
  explicit LinkConstants(const ChannelParams& params)
      : pc(params.tx_power_w * LinearFromDb(params.near_field_loss_db)),
        rad_to_scaled((180.0 / std::numbers::pi) / params.beamwidth_deg),
        slope_db(params.gain_slope_db),
        floor_db(params.gain_floor_db),
        db_to_ln(std::numbers::ln10 / 10.0),
        half_alpha(params.pathloss_exponent / 2.0) {}
  // S for squared horizontal distance d2 and height h (inv_h = 1/h, h2 = h^2).
  double ReceivedW(double d2, double inv_h, double h2) const {
    const double x = std::atan(std::sqrt(d2) * inv_h) * rad_to_scaled;
    const double gain_db = -std::min(floor_db, slope_db * x * x);
    return pc * std::exp(gain_db * db_to_ln - half_alpha * std::log(d2 + h2));
  }
  double pc, rad_to_scaled, slope_db, floor_db, db_to_ln, half_alpha;
};

}  // namespace

void ReceivedPowersW(const ChannelParams& params, std::span<const double> user_x_m,
                     std::span<const double> user_y_m, double uav_x_m, double uav_y_m,
                     double uav_height_m, std::span<double> out_w) {
  const LinkConstants k(params);
  const double inv_h = 1.0 / uav_height_m, h2 = uav_height_m * uav_height_m;
  const double* __restrict ux = user_x_m.data();
  const double* __restrict uy = user_y_m.data();
  double* __restrict out = out_w.data();
  const std::size_t n = user_x_m.size();
#pragma omp simd
  for (std::size_t j = 0; j < n; ++j) {
    const double dx = ux[j] - uav_x_m, dy = uy[j] - uav_y_m;
    out[j] = k.ReceivedW(dx * dx + dy * dy, inv_h, h2);
  }
}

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

  const LinkConstants k(params);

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
      const double s = k.ReceivedW(dx * dx + dy * dy, inv_h, h2);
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

double StepBitsWithCandidate(const ChannelParams& params, double timestep_s,
                             std::span<const double> s_w, std::span<const double> total_others_w,
                             std::span<const double> best_others_w) {
  const double noise = params.noise_power_w;
  const double* __restrict s = s_w.data();
  const double* __restrict tot = total_others_w.data();
  const double* __restrict best = best_others_w.data();
  const std::size_t n = s_w.size();
  double bits = 0.0;
#pragma omp simd reduction(+ : bits)
  for (std::size_t j = 0; j < n; ++j) {
    const bool own = s[j] > best[j];
    const double serving = own ? s[j] : best[j];
    const double interference = tot[j] + s[j] - serving;
    bits += std::log2(1.0 + serving / (interference + noise));
  }
  return bits * timestep_s * params.bandwidth_hz;
}

}  // namespace fwuav
