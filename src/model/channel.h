#ifndef FWUAV_MODEL_CHANNEL_H_
#define FWUAV_MODEL_CHANNEL_H_

#include <cstdint>
#include <span>
#include <vector>

#include "model/channel_params.h"

namespace fwuav {

// Received power of a user from a UAV at horizontal distance d and height h > 0 [W]. Scalar
// reference implementation in double precision (libm), for every model of params.model:
//   paper (model.md §3 eq. 2):  S = p * c * mu(theta) * (d^2 + h^2)^(-alpha/2)
//   §11 models:                 S = p * mu(theta) * 10^(-PL/10)
// with c and mu converted from dB to linear, mu = 1 for AntennaPattern::kIsotropic, and PL the
// model's path loss (air_to_ground.h) at f_c = params.carrier_ghz, combined over the LoS state
// by DbMeanLossDb or PowerMeanLossDb (params.los). Throws InputError where
// ValidateChannelParams does, and for LosMode::kSampled (a link's power then needs its key:
// SampledReceivedPowerW).
double ReceivedPowerW(double horizontal_distance_m, double height_m, const ChannelParams& params);

// LosMode::kSampled (a §11 model): the scalar reference of user `user` at (user_x, user_y) from a
// UAV at (uav_x, uav_y, h): S = p mu 10^(-PL/10), PL = PL_LoS + sigma_LoS z if u_los < P_LoS,
// else PL_NLoS + sigma_NLoS z, with (u_los, z) = DrawLink(params.channel_seed, user, the UAV's
// cell) (channel_draws.h; z = 0 for Al-Hourani). Throws InputError for any other selection.
double SampledReceivedPowerW(const ChannelParams& params, std::uint32_t user, double user_x_m,
                             double user_y_m, double uav_x_m, double uav_y_m, double uav_height_m);

struct LinkLossDb;
// The §11 model's LinkLossDb at horizontal distance d and height h (params.model != kPaper).
LinkLossDb ModelLinkLossDb(double horizontal_distance_m, double height_m,
                           const ChannelParams& params);

// Throws InputError for an enumerator out of range, a carrier frequency that is not positive and
// finite, or (LosMode::kSampled) a decorrelation distance that is not.
// Every entry point below calls it (once per call, not per link).
void ValidateChannelParams(const ChannelParams& params);

// SINR of the serving link (model.md §3 eq. 3): S_serving / (sum of other S + sigma^2).
double Sinr(double serving_w, double interference_w, const ChannelParams& params);

// Bits delivered to one user in one timestep (model.md §3 eq. 4): tau * B * log2(1 + SINR).
double ThroughputBits(double sinr, double timestep_s, const ChannelParams& params);

// Per-user result buffers of the vectorised channel step, sized once and reused, so that a
// step allocates nothing.
struct LinkWorkspace {
  std::vector<double> best_w;         // strongest received power per user [W]
  std::vector<double> total_w;        // sum of received powers per user [W]
  std::vector<double> bits;           // throughput per user this step [bits]
  std::vector<std::int32_t> serving;  // index of the serving UAV per user
  void Resize(std::size_t users);
};

// The hot loop: one timestep of model.md §3 for all users and all UAVs, U x N link evaluations.
// Each user associates to the UAV of largest received power (ties: lowest index), gets
// tau B log2(1 + SINR) bits; per-UAV sums are written to throughput_bits[i] and users_served[i].
// Positions in metres; heights must be > 0. Fixed-sequence vector math (channel_kernel.cc,
// channel_model_kernel.cc): the same bits in every build type. The paper model: each received
// power within 6.2e-7 relative of ReceivedPowerW (single-precision logarithm and exponential),
// sums and rates in double. The §11 models: db-mean and power-mean in single precision, each
// power within 4e-6 relative (measured 2.34e-6); sampled in double, within 2e-8.
void ChannelStep(const ChannelParams& params, double timestep_s, std::span<const double> user_x_m,
                 std::span<const double> user_y_m, std::span<const double> uav_x_m,
                 std::span<const double> uav_y_m, std::span<const double> uav_height_m,
                 LinkWorkspace& workspace, std::span<double> throughput_bits,
                 std::span<std::int32_t> users_served);

// Received power S_j of every user j from one UAV at (x, y, h) (eq. 2), vectorised like
// ChannelStep, with the same per-link arithmetic: out[j] = S(||user_j - uav||, h).
void ReceivedPowersW(const ChannelParams& params, std::span<const double> user_x_m,
                     std::span<const double> user_y_m, double uav_x_m, double uav_y_m,
                     double uav_height_m, std::span<double> out_w);

// Bits delivered in one timestep to all users when one UAV, received at powers s_w[j], joins the
// others, whose powers at user j sum to total_others_w[j] with strongest best_others_w[j]:
// each user takes the stronger server, SINR and tau B log2(1 + SINR) as in ChannelStep.
// (Used by the oracle to evaluate one UAV's candidate orbits against fixed others.)
double StepBitsWithCandidate(const ChannelParams& params, double timestep_s,
                             std::span<const double> s_w, std::span<const double> total_others_w,
                             std::span<const double> best_others_w);

}  // namespace fwuav

#endif  // FWUAV_MODEL_CHANNEL_H_
