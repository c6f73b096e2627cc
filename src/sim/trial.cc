#include "sim/trial.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fwuav {

double AreaSideM(int uavs, double uav_density_per_km2) {
  return std::sqrt(uavs / uav_density_per_km2) * 1000.0;
}

std::int64_t PoissonVariate(double mean, Rng& rng) {
  // A sum of independent Poisson variates is Poisson with the summed mean, so large means are
  // split into chunks of at most 500, where exp(-chunk) is far from underflow; each chunk is
  // drawn by inversion of its CDF with one uniform.
  constexpr double kChunk = 500.0;
  std::int64_t total = 0;
  while (mean > 0.0) {
    const double lambda = std::min(mean, kChunk);
    mean -= lambda;
    const double u = Uniform01(rng);
    double p = std::exp(-lambda);
    double cdf = p;
    std::int64_t k = 0;
    while (u > cdf && p > 0.0) {
      ++k;
      p *= lambda / static_cast<double>(k);
      cdf += p;
    }
    total += k;
  }
  return total;
}

namespace {

double SquaredDistance(double ax, double ay, double bx, double by) {
  const double dx = ax - bx, dy = ay - by;
  return dx * dx + dy * dy;
}

// Index of the nearest center to point (x, y); ties go to the lowest index.
int NearestCenter(double x, double y, const Centers& c) {
  int best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < c.x_m.size(); ++i) {
    const double d2 = SquaredDistance(x, y, c.x_m[i], c.y_m[i]);
    if (d2 < best_d2) best_d2 = d2, best = static_cast<int>(i);
  }
  return best;
}

}  // namespace

Centers KMeans(std::span<const double> x_m, std::span<const double> y_m, int k, int max_iterations,
               Rng& rng) {
  const std::size_t n = x_m.size();
  if (k < 1 || n < static_cast<std::size_t>(k)) {
    throw std::invalid_argument("KMeans: need at least k = " + std::to_string(k) + " points, got " +
                                std::to_string(n));
  }
  Centers c;
  // k-means++ seeding (Arthur & Vassilvitskii 2007): first center uniform, each next one drawn
  // with probability proportional to the squared distance to the nearest chosen center.
  std::size_t first = UniformIndex(rng, n);
  c.x_m.push_back(x_m[first]);
  c.y_m.push_back(y_m[first]);
  std::vector<double> d2(n);
  for (std::size_t j = 0; j < n; ++j) d2[j] = SquaredDistance(x_m[j], y_m[j], c.x_m[0], c.y_m[0]);
  while (c.x_m.size() < static_cast<std::size_t>(k)) {
    const double sum = std::accumulate(d2.begin(), d2.end(), 0.0);
    std::size_t pick = 0;
    if (sum > 0.0) {
      double target = Uniform01(rng) * sum;
      pick = n - 1;
      for (std::size_t j = 0; j < n; ++j) {
        target -= d2[j];
        if (target < 0.0) {
          pick = j;
          break;
        }
      }
    } else {
      pick = UniformIndex(rng, n);  // all points coincide with chosen centers
    }
    c.x_m.push_back(x_m[pick]);
    c.y_m.push_back(y_m[pick]);
    for (std::size_t j = 0; j < n; ++j) {
      d2[j] = std::min(d2[j], SquaredDistance(x_m[j], y_m[j], c.x_m.back(), c.y_m.back()));
    }
  }
  // Lloyd iterations.
  std::vector<int> assign(n, -1);
  std::vector<double> sum_x(k), sum_y(k);
  std::vector<int> count(k);
  for (int iter = 0; iter < max_iterations; ++iter) {
    bool changed = false;
    for (std::size_t j = 0; j < n; ++j) {
      const int a = NearestCenter(x_m[j], y_m[j], c);
      changed |= (a != assign[j]);
      assign[j] = a;
    }
    if (!changed) break;
    std::fill(sum_x.begin(), sum_x.end(), 0.0);
    std::fill(sum_y.begin(), sum_y.end(), 0.0);
    std::fill(count.begin(), count.end(), 0);
    for (std::size_t j = 0; j < n; ++j) {
      sum_x[assign[j]] += x_m[j];
      sum_y[assign[j]] += y_m[j];
      ++count[assign[j]];
    }
    for (int i = 0; i < k; ++i) {
      if (count[i] > 0) {
        c.x_m[i] = sum_x[i] / count[i];
        c.y_m[i] = sum_y[i] / count[i];
        continue;
      }
      // Empty cluster: re-seed at the point farthest from its own center.
      std::size_t far = 0;
      double far_d2 = -1.0;
      for (std::size_t j = 0; j < n; ++j) {
        const double dj = SquaredDistance(x_m[j], y_m[j], c.x_m[assign[j]], c.y_m[assign[j]]);
        if (dj > far_d2) far_d2 = dj, far = j;
      }
      c.x_m[i] = x_m[far];
      c.y_m[i] = y_m[far];
      assign[far] = i;
    }
  }
  return c;
}

std::vector<std::vector<int>> NearestNeighbours(std::span<const double> x_m,
                                                std::span<const double> y_m, int count) {
  const int u = static_cast<int>(x_m.size());
  std::vector<std::vector<int>> result(u);
  std::vector<int> others;
  for (int i = 0; i < u; ++i) {
    others.clear();
    for (int k = 0; k < u; ++k) {
      if (k != i) others.push_back(k);
    }
    auto d2 = [&](int k) { return SquaredDistance(x_m[i], y_m[i], x_m[k], y_m[k]); };
    std::stable_sort(others.begin(), others.end(), [&](int a, int b) { return d2(a) < d2(b); });
    others.resize(
        std::min<std::size_t>(others.size(), static_cast<std::size_t>(std::max(count, 0))));
    result[i] = others;
  }
  return result;
}

void DrawThomasUsers(double area_m, const TrialParams& p, Rng& rng, std::vector<double>& x_m,
                     std::vector<double>& y_m) {
  x_m.clear();
  y_m.clear();
  const double sigma = p.cluster_sigma_m;
  const double margin = 3.0 * sigma;
  const double wide = area_m + 2.0 * margin;  // the area widened by 3 sigma on every side
  const std::int64_t parents = PoissonVariate(p.cluster_density_per_km2 * wide * wide * 1e-6, rng);
  const double per_parent = p.user_density_per_km2 / p.cluster_density_per_km2;
  for (std::int64_t k = 0; k < parents; ++k) {
    const double px = Uniform01(rng) * wide - margin;
    const double py = Uniform01(rng) * wide - margin;
    const std::int64_t daughters = PoissonVariate(per_parent, rng);
    for (std::int64_t j = 0; j < daughters; ++j) {
      const auto [dx, dy] = StandardNormalPair(rng);
      const double x = px + sigma * dx, y = py + sigma * dy;
      if (x >= 0.0 && x <= area_m && y >= 0.0 && y <= area_m) {
        x_m.push_back(x);
        y_m.push_back(y);
      }
    }
  }
}

Trial DrawTrial(int uavs, const TrialParams& trial_params, const FlightParams& flight, Rng& rng) {
  if (uavs < 1) throw std::invalid_argument("DrawTrial: uavs must be >= 1");
  Trial t;
  t.area_m = AreaSideM(uavs, trial_params.uav_density_per_km2);
  const auto too_few = [&](int attempt) {
    if (attempt >= trial_params.max_redraws) {
      throw std::runtime_error("DrawTrial: fewer users than UAVs in " +
                               std::to_string(trial_params.max_redraws) +
                               " draws; raise trial.user_density_per_km2");
    }
  };
  if (trial_params.users == UserModel::kThomas) {
    for (int attempt = 0;; ++attempt) {
      DrawThomasUsers(t.area_m, trial_params, rng, t.user_x_m, t.user_y_m);
      if (t.users() >= uavs) break;
      too_few(attempt);
    }
  } else {
    // The paper's PPP: the count, then the positions (these draws, in this order, are the
    // default trials; keep them).
    const double mean_users = trial_params.user_density_per_km2 * (t.area_m * t.area_m) * 1e-6;
    std::int64_t n = 0;
    for (int attempt = 0;; ++attempt) {
      n = PoissonVariate(mean_users, rng);
      if (n >= uavs) break;
      too_few(attempt);
    }
    t.user_x_m.resize(n);
    t.user_y_m.resize(n);
    for (std::int64_t j = 0; j < n; ++j) {
      t.user_x_m[j] = Uniform01(rng) * t.area_m;
      t.user_y_m[j] = Uniform01(rng) * t.area_m;
    }
  }
  Centers c = KMeans(t.user_x_m, t.user_y_m, uavs, trial_params.kmeans_max_iterations, rng);
  t.center_x_m = std::move(c.x_m);
  t.center_y_m = std::move(c.y_m);
  t.phase_rad.resize(uavs);
  for (int i = 0; i < uavs; ++i) t.phase_rad[i] = Uniform01(rng) * 2.0 * std::numbers::pi;
  t.radius_m.assign(uavs, flight.radius_min_m);
  t.height_m.assign(uavs, flight.initial_height_m);
  t.neighbours = NearestNeighbours(t.center_x_m, t.center_y_m, trial_params.neighbours);
  return t;
}

}  // namespace fwuav
