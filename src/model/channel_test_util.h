#ifndef FWUAV_MODEL_CHANNEL_TEST_UTIL_H_
#define FWUAV_MODEL_CHANNEL_TEST_UTIL_H_

// Test helpers of the channel tests: random layouts and the scalar reference of one step.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "model/channel.h"
#include "model/energy.h"
#include "util/rng.h"

namespace fwuav::testing {

// n users and u UAVs placed uniformly in [0, side_m]^2, UAV heights uniform in [20, 300] m.
struct Layout {
  std::vector<double> ux, uy, vx, vy, vh;
};

inline Layout RandomLayout(std::uint64_t seed, int n, int u, double side_m) {
  Rng rng(seed);
  Layout l{std::vector<double>(n), std::vector<double>(n), std::vector<double>(u),
           std::vector<double>(u), std::vector<double>(u)};
  for (int j = 0; j < n; ++j) l.ux[j] = side_m * Uniform01(rng), l.uy[j] = side_m * Uniform01(rng);
  for (int i = 0; i < u; ++i) {
    l.vx[i] = side_m * Uniform01(rng);
    l.vy[i] = side_m * Uniform01(rng);
    l.vh[i] = 20.0 + 280.0 * Uniform01(rng);
  }
  return l;
}

// model.md §3 by the scalar formulas: each user's strongest UAV (lowest index on ties), and per UAV
// the bits tau B log2(1 + SINR) of its users and their number.
struct ReferenceStep {
  std::vector<int> serving;  // per user
  std::vector<double> bits;  // per UAV
  std::vector<int> served;   // per UAV
};

inline ReferenceStep ScalarStep(const ChannelParams& p, double timestep_s, const Layout& l) {
  const std::size_t n = l.ux.size(), u = l.vx.size();
  ReferenceStep r{std::vector<int>(n), std::vector<double>(u, 0.0), std::vector<int>(u, 0)};
  for (std::size_t j = 0; j < n; ++j) {
    double best = -1.0, total = 0.0;
    int arg = 0;
    for (std::size_t i = 0; i < u; ++i) {
      const double s = ReceivedPowerW(std::hypot(l.ux[j] - l.vx[i], l.uy[j] - l.vy[i]), l.vh[i], p);
      total += s;
      if (s > best) best = s, arg = static_cast<int>(i);
    }
    r.serving[j] = arg;
    r.bits[arg] += ThroughputBits(Sinr(best, total - best, p), timestep_s, p);
    ++r.served[arg];
  }
  return r;
}

// One random trial of the episode tests: U UAVs on circular orbits at fixed heights over static
// users (the paper's densities: a square of side sqrt(5 U) km with ~50 U users, a quarter of
// them within 300 m of a centre, so that many links fall inside the antenna cone), T steps of
// tau = 2 s under `channel`; {total bits, EE bits/J} by the kernel (ChannelStep) and by the scalar
// reference (ReceivedPowerW).
struct EpisodePair {
  double fast_bits, fast_ee, ref_bits, ref_ee;
};

inline EpisodePair RunEpisodePair(const ChannelParams& channel, std::mt19937_64& rng, int uavs,
                                  int steps) {
  const FixedWingParams airframe;
  const double tau = 2.0;
  const double side_m = 1000.0 * std::sqrt(5.0 * uavs);
  std::uniform_real_distribution<double> pos(0.0, side_m), height(20.0, 300.0), radius(50.0, 500.0),
      unit(0.0, 1.0);
  std::poisson_distribution<int> users(50.0 * uavs);
  const int n = std::max(1, users(rng));
  std::vector<double> cx(uavs), cy(uavs), r(uavs), h(uavs), phase(uavs), speed(uavs);
  for (int i = 0; i < uavs; ++i) {
    cx[i] = pos(rng), cy[i] = pos(rng), h[i] = height(rng), r[i] = radius(rng);
    phase[i] = 2.0 * std::numbers::pi * unit(rng);
    speed[i] = OptimalSpeedMps(r[i], airframe);
  }
  std::vector<double> ux(n), uy(n);
  for (int j = 0; j < n; ++j) {
    if (j % 4 == 0) {
      const int i = static_cast<int>(unit(rng) * uavs) % uavs;
      const double a = 2.0 * std::numbers::pi * unit(rng), d = 300.0 * std::sqrt(unit(rng));
      ux[j] = cx[i] + d * std::cos(a), uy[j] = cy[i] + d * std::sin(a);
    } else {
      ux[j] = pos(rng), uy[j] = pos(rng);
    }
  }
  LinkWorkspace ws;
  std::vector<double> x(uavs), y(uavs), bits(uavs);
  std::vector<std::int32_t> served(uavs);
  EpisodePair result{0.0, 0.0, 0.0, 0.0};
  double energy_j = 0.0;
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < uavs; ++i) {
      x[i] = cx[i] + r[i] * std::cos(phase[i]);
      y[i] = cy[i] + r[i] * std::sin(phase[i]);
      phase[i] += speed[i] * tau / r[i];
      energy_j += tau * FixedWingPowerW(r[i], speed[i], airframe);
    }
    ChannelStep(channel, tau, ux, uy, x, y, h, ws, bits, served);
    for (double b : bits) result.fast_bits += b;
    for (int j = 0; j < n; ++j) {
      double best = -1.0, total = 0.0;
      for (int i = 0; i < uavs; ++i) {
        const double s = ReceivedPowerW(std::hypot(ux[j] - x[i], uy[j] - y[i]), h[i], channel);
        total += s;
        best = std::max(best, s);
      }
      result.ref_bits += ThroughputBits(Sinr(best, total - best, channel), tau, channel);
    }
  }
  result.fast_ee = result.fast_bits / energy_j;
  result.ref_ee = result.ref_bits / energy_j;
  return result;
}

// One step's bits of UAV 0 joining UAVs 1..4 (StepBitsWithCandidate over ReceivedPowersW, as the
// oracle scores a candidate) and by the scalar reference, for n users and 5 UAVs drawn uniformly
// in a 3 km square (heights 20-300 m) from `rng`.
struct CandidatePair {
  double got, expected;
};

inline CandidatePair CandidateBits(const ChannelParams& p, std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> pos(0.0, 3000.0), height(20.0, 300.0);
  const int u = 5;
  std::vector<double> ux(n), uy(n), vx(u), vy(u), vh(u);
  for (int j = 0; j < n; ++j) ux[j] = pos(rng), uy[j] = pos(rng);
  for (int i = 0; i < u; ++i) vx[i] = pos(rng), vy[i] = pos(rng), vh[i] = height(rng);
  std::vector<double> total(n, 0.0), best(n, 0.0), s(n);
  for (int i = 1; i < u; ++i) {
    ReceivedPowersW(p, ux, uy, vx[i], vy[i], vh[i], s);
    for (int j = 0; j < n; ++j) total[j] += s[j], best[j] = std::max(best[j], s[j]);
  }
  ReceivedPowersW(p, ux, uy, vx[0], vy[0], vh[0], s);
  CandidatePair r{StepBitsWithCandidate(p, 2.0, s, total, best), 0.0};
  for (int j = 0; j < n; ++j) {
    double ref_best = 0.0, ref_total = 0.0;
    for (int i = 0; i < u; ++i) {
      const double si = ReceivedPowerW(std::hypot(ux[j] - vx[i], uy[j] - vy[i]), vh[i], p);
      ref_total += si;
      ref_best = std::max(ref_best, si);
    }
    r.expected += ThroughputBits(Sinr(ref_best, ref_total - ref_best, p), 2.0, p);
  }
  return r;
}

}  // namespace fwuav::testing

#endif  // FWUAV_MODEL_CHANNEL_TEST_UTIL_H_
