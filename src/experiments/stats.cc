#include "experiments/stats.h"

#include <cmath>

namespace fwuav {

double StudentT975(int dof) {
  static constexpr double kTable[31] = {0.0,   12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
                                        2.306, 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
                                        2.120, 2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069,
                                        2.064, 2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return 0.0;
  if (dof <= 30) return kTable[dof];
  // Cornish-Fisher expansion of t around z = 1.959964 (Abramowitz & Stegun 26.7.5).
  const double z = 1.959963984540054, z3 = z * z * z, z5 = z3 * z * z, n = dof;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n);
}

MeanCi MeanCi95(std::span<const double> values) {
  MeanCi r;
  const std::size_t n = values.size();
  if (n == 0) return r;
  double sum = 0.0;
  for (double v : values) sum += v;
  r.mean = sum / n;
  if (n < 2) return r;
  double ss = 0.0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.ci95 = StudentT975(static_cast<int>(n) - 1) * std::sqrt(ss / (n - 1) / n);
  return r;
}

}  // namespace fwuav
