#include "sim/kinematics.h"

namespace fwuav {

namespace {
// Bounds are compared with a tolerance of a micrometre so that repeated +/- increments
// (10 m, 5 m in floating point) never drift across a bound.
constexpr double kBoundSlackM = 1e-6;
}  // namespace

bool ActionStaysInBounds(OrbitShape shape, int action, const FlightParams& params) {
  switch (action) {
    case kRadiusUp:
      return shape.radius_m + params.radius_step_m <= params.radius_max_m + kBoundSlackM;
    case kRadiusDown:
      return shape.radius_m - params.radius_step_m >= params.radius_min_m - kBoundSlackM;
    case kHeightUp:
      return shape.height_m + params.height_step_m <= params.height_max_m + kBoundSlackM;
    case kHeightDown:
      return shape.height_m - params.height_step_m >= params.height_min_m - kBoundSlackM;
    default:
      return true;
  }
}

OrbitShape ApplyAction(OrbitShape shape, int action, const FlightParams& params) {
  if (!ActionStaysInBounds(shape, action, params)) return shape;
  switch (action) {
    case kRadiusUp:
      shape.radius_m += params.radius_step_m;
      break;
    case kRadiusDown:
      shape.radius_m -= params.radius_step_m;
      break;
    case kHeightUp:
      shape.height_m += params.height_step_m;
      break;
    case kHeightDown:
      shape.height_m -= params.height_step_m;
      break;
    default:
      break;
  }
  return shape;
}

double PhaseAdvanceRad(double radius_m, double speed_mps, double timestep_s) {
  return speed_mps * timestep_s / radius_m;
}

}  // namespace fwuav
