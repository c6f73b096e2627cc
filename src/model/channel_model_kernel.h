#ifndef FWUAV_MODEL_CHANNEL_MODEL_KERNEL_H_
#define FWUAV_MODEL_CHANNEL_MODEL_KERNEL_H_

// The vectorised kernels of the §11 channel models (channel_model_kernel.cc), behind channel.h's
// ReceivedPowersW and ChannelStep: channel_kernel.cc runs the paper model itself and hands every
// other params.model here. Internal to the model layer.

#include <cmath>
#include <span>

#include "model/channel.h"
#include "model/channel_params.h"

namespace fwuav::channel_kernel {

// Padding coordinate of the lanes of a tail: far from every UAV (out of every cone) and finite.
inline constexpr double kPadM = 1e6;

// x = hi + lo with hi a multiple of 2^-12 (so that sums and small-integer multiples of such
// parts are exact in float).
inline double HighPart(double x) { return std::nearbyint(x * 4096.0) / 4096.0; }

// In the antenna cone (the angle needed) iff d^2 < ConeTan2(p) h^2 (channel_kernel.cc).
double ConeTan2(const ChannelParams& p);

// ReceivedPowersW and ChannelStep (without the per-UAV sums) for params.model != kPaper; they
// validate params (ValidateChannelParams), once per change of the parameters per thread.
void ModelReceivedPowersW(const ChannelParams& params, std::span<const double> user_x_m,
                          std::span<const double> user_y_m, double uav_x_m, double uav_y_m,
                          double uav_height_m, std::span<double> out_w);
void ModelChannelStep(const ChannelParams& params, double timestep_s,
                      std::span<const double> user_x_m, std::span<const double> user_y_m,
                      std::span<const double> uav_x_m, std::span<const double> uav_y_m,
                      std::span<const double> uav_height_m, LinkWorkspace& workspace);

}  // namespace fwuav::channel_kernel

#endif  // FWUAV_MODEL_CHANNEL_MODEL_KERNEL_H_
