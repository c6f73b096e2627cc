#include "model/channel.h"

#include <cmath>
#include <string>

#include "model/air_to_ground.h"
#include "model/antenna.h"
#include "model/channel_draws.h"
#include "util/errors.h"

namespace fwuav {

void ValidateChannelParams(const ChannelParams& params) {
  switch (params.model) {
    case ChannelModel::kPaper:
      break;
    case ChannelModel::kAlHourani:
      switch (params.environment) {
        case AlHouraniEnvironment::kSuburban:
        case AlHouraniEnvironment::kUrban:
        case AlHouraniEnvironment::kDenseUrban:
        case AlHouraniEnvironment::kHighriseUrban:
          break;
        default:
          throw InputError("channel.environment: unknown Al-Hourani environment " +
                           std::to_string(static_cast<int>(params.environment)));
      }
      [[fallthrough]];
    case ChannelModel::kUmaAv:
    case ChannelModel::kUmiAv:
      if (params.los == LosMode::kSampled &&
          !(params.decorrelation_m > 0.0 && std::isfinite(params.decorrelation_m))) {
        throw InputError("channel.decorrelation_m must be positive and finite, not " +
                         std::to_string(params.decorrelation_m));
      }
      if (params.los != LosMode::kDbMean && params.los != LosMode::kPowerMean &&
          params.los != LosMode::kSampled) {
        throw InputError("channel.los: unknown LoS mode " +
                         std::to_string(static_cast<int>(params.los)));
      }
      if (!(params.carrier_ghz > 0.0) || !std::isfinite(params.carrier_ghz)) {
        throw InputError("channel.carrier_ghz must be positive and finite, not " +
                         std::to_string(params.carrier_ghz));
      }
      break;
    default:
      throw InputError("channel.model: unknown channel model " +
                       std::to_string(static_cast<int>(params.model)));
  }
  if (params.antenna != AntennaPattern::kCone && params.antenna != AntennaPattern::kIsotropic) {
    throw InputError("channel.antenna: unknown antenna pattern " +
                     std::to_string(static_cast<int>(params.antenna)));
  }
}

double ReceivedPowerW(double horizontal_distance_m, double height_m, const ChannelParams& params) {
  const double d = horizontal_distance_m;
  const double h = height_m;
  const double gain = params.antenna == AntennaPattern::kIsotropic
                          ? 1.0
                          : LinearFromDb(AntennaGainDb(OffVerticalAngleDeg(d, h), params));
  if (params.model == ChannelModel::kPaper) {
    return params.tx_power_w * LinearFromDb(params.near_field_loss_db) * gain *
           std::pow(d * d + h * h, -params.pathloss_exponent / 2.0);
  }
  ValidateChannelParams(params);
  if (params.los == LosMode::kSampled) {
    throw InputError("channel.los = sampled: a link's power needs its key (SampledReceivedPowerW)");
  }
  const LinkLossDb link = ModelLinkLossDb(d, h, params);
  const double loss_db =
      params.los == LosMode::kPowerMean ? PowerMeanLossDb(link) : DbMeanLossDb(link);
  return params.tx_power_w * gain * LinearFromDb(-loss_db);
}

double SampledReceivedPowerW(const ChannelParams& params, std::uint32_t user, double user_x_m,
                             double user_y_m, double uav_x_m, double uav_y_m, double uav_height_m) {
  ValidateChannelParams(params);
  if (params.model == ChannelModel::kPaper || params.los != LosMode::kSampled) {
    throw InputError("SampledReceivedPowerW: needs a §11 model with channel.los = sampled");
  }
  const double dx = user_x_m - uav_x_m, dy = user_y_m - uav_y_m;
  const double d = std::sqrt(dx * dx + dy * dy);
  const double h = uav_height_m;
  const double gain = params.antenna == AntennaPattern::kIsotropic
                          ? 1.0
                          : LinearFromDb(AntennaGainDb(OffVerticalAngleDeg(d, h), params));
  const LinkLossDb link = ModelLinkLossDb(d, h, params);
  const LinkDraws draws =
      DrawLink(params.channel_seed, user, CellOf(uav_x_m, uav_y_m, h, params.decorrelation_m),
               params.model != ChannelModel::kAlHourani);
  const bool los = draws.u_los < link.p_los;
  const double loss_db = los ? link.los_db + link.sigma_los_db * draws.normal
                             : link.nlos_db + link.sigma_nlos_db * draws.normal;
  return params.tx_power_w * gain * LinearFromDb(-loss_db);
}

LinkLossDb ModelLinkLossDb(double d, double h, const ChannelParams& params) {
  LinkLossDb link;
  switch (params.model) {
    case ChannelModel::kAlHourani:
      link = AlHouraniLossDb(params.environment, d, h, params.carrier_ghz);
      break;
    case ChannelModel::kUmaAv:
      link = UmaAvLossDb(d, h, params.carrier_ghz);
      break;
    default:  // kUmiAv (ValidateChannelParams rejected everything else)
      link = UmiAvLossDb(d, h, params.carrier_ghz);
      break;
  }
  return link;
}

double Sinr(double serving_w, double interference_w, const ChannelParams& params) {
  return serving_w / (interference_w + params.noise_power_w);
}

double ThroughputBits(double sinr, double timestep_s, const ChannelParams& params) {
  return timestep_s * params.bandwidth_hz * std::log2(1.0 + sinr);
}

void LinkWorkspace::Resize(std::size_t users) {
  best_w.resize(users);
  total_w.resize(users);
  bits.resize(users);
  serving.resize(users);
}

}  // namespace fwuav
