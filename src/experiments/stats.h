#ifndef FWUAV_EXPERIMENTS_STATS_H_
#define FWUAV_EXPERIMENTS_STATS_H_

#include <span>

namespace fwuav {

struct MeanCi {
  double mean = 0.0;
  double ci95 = 0.0;  // half-width of the 95 % confidence interval of the mean (Student t)
};

// Sample mean and 95 % CI half-width t_{0.975, n-1} s / sqrt(n); ci95 = 0 for n < 2.
MeanCi MeanCi95(std::span<const double> values);

// The 0.975 quantile of Student's t with `dof` degrees of freedom (exact table to 30, then the
// Cornish-Fisher expansion, within 1e-4 of the exact value).
double StudentT975(int dof);

}  // namespace fwuav

#endif  // FWUAV_EXPERIMENTS_STATS_H_
