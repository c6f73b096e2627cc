#ifndef FWUAV_MODEL_CHANNEL_PARAMS_H_
#define FWUAV_MODEL_CHANNEL_PARAMS_H_

#include <cstdint>

namespace fwuav {

// The path-loss law of the received power (model.md §3 for `kPaper`, §11 for the others).
enum class ChannelModel : std::int32_t {
  kPaper,      // S = p c mu(theta) r^-alpha, every link line-of-sight (the default)
  kAlHourani,  // Al-Hourani et al. 2014, with `ChannelParams::environment`
  kUmaAv,      // 3GPP TR 36.777 UMa-AV, by reciprocity (a stress test)
  kUmiAv,      // 3GPP TR 36.777 UMi-AV, by reciprocity (a stress test)
};

// Al-Hourani, Kandeepan and Lardner (IEEE WCL 2014): the four environments' fits at 2 GHz
// (model.md §11; the fits themselves are in air_to_ground.h).
enum class AlHouraniEnvironment : std::int32_t { kSuburban, kUrban, kDenseUrban, kHighriseUrban };

// The UAV's antenna: the down-tilted cone of model.md §3 eq. 1, or mu = 1 (0 dB) everywhere.
enum class AntennaPattern : std::int32_t { kCone, kIsotropic };

// How the §11 models combine their LoS and NLoS path losses: the dB average P PL_LoS +
// (1 - P) PL_NLoS, the received power averaged, or `kSampled`: a Bernoulli LoS state and (3GPP)
// shadowing per link, drawn from the link's geometry key (channel_draws.h, model.md §11). The
// paper model ignores `los`.
enum class LosMode : std::int32_t { kDbMean, kPowerMean, kSampled };

// Radio channel of model.md §3 (all links line-of-sight, shared band) and the §11 models.
//
// No padding: the channel kernel keeps per-thread constants for the last parameters seen and
// compares them bytewise (channel_kernel.cc), so every byte of the struct is a member's value
// (ten doubles, one 64-bit seed, then four 32-bit enums: 104 bytes, a multiple of the
// alignment).
struct ChannelParams {
  double tx_power_w = 1.0;            // UAV transmit power p [W]
  double near_field_loss_db = -38.4;  // near-field path loss c [dB] (paper model only)
  double pathloss_exponent = 2.1;     // alpha [-] (paper model only)
  double noise_power_w = 8e-13;       // sigma^2 [W]
  double bandwidth_hz = 20e6;         // per-user bandwidth B [Hz] [decided]
  double beamwidth_deg = 30.0;        // eta: full half-power beamwidth [deg]
  double gain_slope_db = 12.0;        // 12 in mu_dB = -min(floor, 12 (theta/eta)^2) [dB]
  double gain_floor_db = 20.0;        // maximum attenuation of the antenna pattern [dB]
  double carrier_ghz = 2.0;           // f_c of the §11 models [GHz]; never the paper's c
  double decorrelation_m = 50.0;      // los = kSampled: horizontal side of a draw's cell [m]
  // los = kSampled: the trial's key of the channel draws (Trial::channel_seed; the Environment
  // and the oracle copy it in per trial; not a configuration key). Ignored otherwise.
  std::uint64_t channel_seed = 0;
  ChannelModel model = ChannelModel::kPaper;
  AlHouraniEnvironment environment = AlHouraniEnvironment::kUrban;  // kAlHourani only
  AntennaPattern antenna = AntennaPattern::kCone;
  LosMode los = LosMode::kDbMean;  // the §11 models only
};
static_assert(sizeof(ChannelParams) ==
                  10 * sizeof(double) + sizeof(std::uint64_t) + 4 * sizeof(std::int32_t),
              "ChannelParams is compared bytewise: it must have no padding");

}  // namespace fwuav

#endif  // FWUAV_MODEL_CHANNEL_PARAMS_H_
