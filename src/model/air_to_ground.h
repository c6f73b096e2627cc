#ifndef FWUAV_MODEL_AIR_TO_GROUND_H_
#define FWUAV_MODEL_AIR_TO_GROUND_H_

// Air-to-ground path loss beyond the paper's all-line-of-sight law (model.md §11): Al-Hourani's
// elevation-angle model and 3GPP TR 36.777's aerial UMa/UMi models (applied by reciprocity, a
// stress test). Scalar reference functions in double precision, units in their names; the
// environment's vectorised kernel is checked against them. Users stand at ground level, so
// d3D = sqrt(d^2 + h^2) with d the horizontal distance and h the UAV's height.

#include "model/channel_params.h"

namespace fwuav {

// The speed of light [m/s], for the free-space term.
inline constexpr double kSpeedOfLightMps = 299'792'458.0;

// Free-space loss at 1 m, 20 log10(4 pi f_c / c0) [dB]: 38.468 dB at 2 GHz (the paper's
// c = -38.4 dB rounds it).
double FreeSpaceLossAt1mDb(double carrier_ghz);

// Elevation angle of the UAV above the user's horizon, atan(h / d) [degrees]; 90 overhead.
double ElevationDeg(double horizontal_m, double height_m);

// A link's large-scale statistics: the line-of-sight probability, the path loss in each state
// and (3GPP only; 0 for Al-Hourani) the shadowing's standard deviation in each state.
struct LinkLossDb {
  double p_los = 1.0;
  double los_db = 0.0;
  double nlos_db = 0.0;
  double sigma_los_db = 0.0;
  double sigma_nlos_db = 0.0;
};

// Al-Hourani, Kandeepan and Lardner (IEEE WCL 2014): the four environments' fits at 2 GHz
// (AlHouraniEnvironment is declared in channel_params.h).
struct AlHouraniFit {
  double a;           // S-curve parameters of P_LoS(theta_e) = 1 / (1 + a exp(-b (theta_e - a)))
  double b;           //   [degrees^-1]
  double eta_los_db;  // excess loss over free space in each state [dB]
  double eta_nlos_db;
};
AlHouraniFit AlHouraniFitOf(AlHouraniEnvironment environment);

// P_LoS and PL_xi = 20 log10(d3D) + FreeSpaceLossAt1mDb(f_c) + eta_xi. The eta are the 2 GHz
// fit: the carrier moves only the free-space term.
LinkLossDb AlHouraniLossDb(AlHouraniEnvironment environment, double horizontal_m, double height_m,
                           double carrier_ghz);

// 3GPP TR 36.777 Annex B, aerial UE in UMa / UMi, by reciprocity: the UAV's height enters the
// height terms clamped to [22.5, 300] m (model.md §11).
LinkLossDb UmaAvLossDb(double horizontal_m, double height_m, double carrier_ghz);
LinkLossDb UmiAvLossDb(double horizontal_m, double height_m, double carrier_ghz);

// Mean path loss over the LoS state, as the path loss in dB averaged (Al-Hourani's convention:
// P PL_LoS + (1 - P) PL_NLoS) or as the received power averaged
// (10^(-PL/10) = P 10^(-PL_LoS/10) + (1 - P) 10^(-PL_NLoS/10)) [dB].
double DbMeanLossDb(const LinkLossDb& link);
double PowerMeanLossDb(const LinkLossDb& link);

}  // namespace fwuav

#endif  // FWUAV_MODEL_AIR_TO_GROUND_H_
