#include "model/energy.h"

#include <cmath>
#include <numbers>

namespace fwuav {

double OptimalSpeedMps(double radius_m, const FixedWingParams& params) {
  const double gr = params.gravity_mps2 * radius_m;
  return std::pow(params.c2 / (3.0 * (params.c1 + params.c2 / (gr * gr))), 0.25);
}

double FixedWingPowerW(double radius_m, double speed_mps, const FixedWingParams& params) {
  const double gr = params.gravity_mps2 * radius_m;
  const double v = speed_mps;
  return (params.c1 + params.c2 / (gr * gr)) * v * v * v + params.c2 / v;
}

double OptimalOrbitPowerW(double radius_m, const FixedWingParams& params) {
  return FixedWingPowerW(radius_m, OptimalSpeedMps(radius_m, params), params);
}

double HoverPowerW(const HoverParams& params) {
  const double weight_n = params.mass_kg * params.gravity_mps2;
  const double disk_m2 = std::numbers::pi * params.rotor_radius_m * params.rotor_radius_m;
  return std::sqrt(weight_n * weight_n * weight_n /
                   (2.0 * disk_m2 * params.rotors * params.air_density_kgpm3));
}

}  // namespace fwuav
