// DrawLinks (channel_draws.h, model.md §11): the channel kernel's call for one group of 16 users
// (its 4 AVX2 registers of doubles), with and without the shadowing (3GPP, Al-Hourani), against
// the scalar implementation it replaced (Random123 per link, then libm's log and cos; kept here
// only as the baseline), measured in the same run:
//   build/release/bench/fwuav_bench --benchmark_filter=BM_DrawLinks
// ns_per_link and cycles_per_link as in env_bench.cc (cycles = Google Benchmark's nominal clock,
// or FWUAV_NOMINAL_GHZ, times the CPU time per link).
// Measured on Zen 3 (AMD EPYC, 2.45 GHz nominal, AVX2), one run, medians of 3: with shadowing
// 125 cycles (51 ns) per link for the baseline, 22 (9.1 ns) for DrawLinks; without, 45 (18 ns)
// and 8.1 (3.3 ns).
#include <Random123/philox.h>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "model/channel_draws.h"

namespace fwuav {
namespace {

// The DrawLinks of commit 9f57cc2 (two scalar Philox calls per link, libm's log and cos).
namespace baseline {

// Random123's scalar Philox inline (channel_draws.cc's wrapper is out of line).
std::array<std::uint32_t, 4> Philox4x32x10(const std::array<std::uint32_t, 4>& ctr,
                                           const std::array<std::uint32_t, 2>& key) {
  r123::Philox4x32_R<10> philox;
  const r123::Philox4x32_R<10>::ctr_type r =
      philox({{ctr[0], ctr[1], ctr[2], ctr[3]}}, {{key[0], key[1]}});
  return {r[0], r[1], r[2], r[3]};
}

double UniformOf(std::uint32_t lo, std::uint32_t hi) {
  const std::uint64_t bits = (static_cast<std::uint64_t>(hi) << 32) | lo;
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

void DrawLinks(std::uint64_t channel_seed, std::uint32_t first_user, std::size_t count,
               const ChannelCell& cell, bool shadowing, double* u_los, double* normal) {
  const std::array<std::uint32_t, 2> key = {static_cast<std::uint32_t>(channel_seed),
                                            static_cast<std::uint32_t>(channel_seed >> 32)};
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t user = first_user + static_cast<std::uint32_t>(k);
    const std::array<std::uint32_t, 4> l =
        Philox4x32x10(DrawCounter(user, cell, DrawPurpose::kLos), key);
    u_los[k] = UniformOf(l[0], l[1]);
  }
  if (!shadowing) return;
  constexpr std::size_t kChunk = 64;
  double u1[kChunk], u2[kChunk];
  for (std::size_t k0 = 0; k0 < count; k0 += kChunk) {
    const std::size_t m = std::min(kChunk, count - k0);
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t user = first_user + static_cast<std::uint32_t>(k0 + k);
      const std::array<std::uint32_t, 4> s =
          Philox4x32x10(DrawCounter(user, cell, DrawPurpose::kShadowing), key);
      u1[k] = 1.0 - UniformOf(s[0], s[1]);
      u2[k] = UniformOf(s[2], s[3]);
    }
    for (std::size_t k = 0; k < m; ++k) {
      normal[k0 + k] = std::sqrt(-2.0 * std::log(u1[k])) * std::cos(2.0 * std::numbers::pi * u2[k]);
    }
  }
}

}  // namespace baseline

double NominalHz() {
  if (const char* ghz = std::getenv("FWUAV_NOMINAL_GHZ")) return std::atof(ghz) * 1e9;
  return benchmark::CPUInfo::Get().cycles_per_second;
}

// Groups of 16 users from one cell per UAV, as SampledPowers calls DrawLinks: users 0..47 of
// 20 UAVs' cells, round robin. impl 0 = the baseline, 1 = DrawLinks.
void BM_DrawLinks(benchmark::State& state) {
  const bool shadowing = state.range(0) != 0;
  const bool current = state.range(1) != 0;
  constexpr std::size_t kN = 16;
  constexpr std::uint32_t kGroups = 3, kCells = 20;
  const std::uint64_t seed = 0x0123456789abcdefULL;
  double u[kN], z[kN];
  std::uint32_t step = 0;
  for (auto _ : state) {
    const std::uint32_t g = step % kGroups, c = step / kGroups % kCells;
    const ChannelCell cell{static_cast<std::int32_t>(c * 7), 3, 10};
    if (current) {
      DrawLinks(seed, g * kN, kN, cell, shadowing, u, z);
    } else {
      baseline::DrawLinks(seed, g * kN, kN, cell, shadowing, u, z);
    }
    benchmark::DoNotOptimize(u);
    benchmark::DoNotOptimize(z);
    benchmark::ClobberMemory();
    ++step;
  }
  const double links = static_cast<double>(kN) * state.iterations();
  state.counters["ns_per_link"] =
      benchmark::Counter(links * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["cycles_per_link"] = benchmark::Counter(
      links / NominalHz(), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DrawLinks)
    ->ArgNames({"shadowing", "impl"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1});

}  // namespace
}  // namespace fwuav
