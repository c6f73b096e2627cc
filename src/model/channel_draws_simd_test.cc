// The vector code of DrawLinks (channel_draws_simd.h, channel_draws_philox.h): Philox against
// Random123's scalar r123::Philox4x32_R<10> on random counters and keys, at every lane width and
// without the intrinsics; DrawLink against DrawLinks at every lane position and group size; the
// logarithm, cosine and Box-Muller against long double at their documented bounds.
#include <Random123/philox.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "model/channel_draws.h"
#include "model/channel_draws_philox.h"

#pragma GCC diagnostic ignored "-Wpsabi"

namespace fwuav {
namespace {

using Words = std::array<std::uint32_t, 4>;

Words Random123Philox(const Words& ctr, std::uint32_t key0, std::uint32_t key1) {
  r123::Philox4x32_R<10> philox;
  const r123::Philox4x32_R<10>::ctr_type r =
      philox({{ctr[0], ctr[1], ctr[2], ctr[3]}}, {{key0, key1}});
  return {r[0], r[1], r[2], r[3]};
}

double UniformOf(std::uint32_t lo, std::uint32_t hi) {  // the scalar definition (channel_draws.h)
  return static_cast<double>(((static_cast<std::uint64_t>(hi) << 32) | lo) >> 11) * 0x1.0p-53;
}

// kCalls random (counter, key) per lane width through the general vector Philox, 2 vectors per
// call; kGeneric: without the pmuludq intrinsics.
template <std::size_t Bytes, bool kGeneric>
void CheckPhiloxAgainstRandom123(std::mt19937_64& rng, int calls) {
  using UV = typename simd::VectorTypes<Bytes>::U64;
  constexpr std::size_t kLanes = Bytes / 8, kK = 2;
  for (int call = 0; call < calls; ++call) {
    const auto key0 = static_cast<std::uint32_t>(rng()), key1 = static_cast<std::uint32_t>(rng());
    simd::Pack<UV, kK> c[4];
    std::vector<Words> ctr(kK * kLanes);
    for (std::size_t k = 0; k < kK; ++k) {
      for (std::size_t l = 0; l < kLanes; ++l) {
        for (std::size_t i = 0; i < 4; ++i) {
          const std::uint64_t r = rng();
          ctr[k * kLanes + l][i] = static_cast<std::uint32_t>(r);
          c[i].v[k][l] = r;  // high halves random: they must be ignored
        }
      }
    }
    draws::Philox4x32x10<kGeneric>(c, key0, key1);
    for (std::size_t k = 0; k < kK; ++k) {
      for (std::size_t l = 0; l < kLanes; ++l) {
        const Words want = Random123Philox(ctr[k * kLanes + l], key0, key1);
        for (std::size_t i = 0; i < 4; ++i) {
          ASSERT_EQ(c[i].v[k][l], want[i]) << Bytes << " bytes, generic " << kGeneric;
        }
      }
    }
  }
}

TEST(ChannelDrawsSimdTest, VectorPhiloxMatchesRandom123) {
  std::mt19937_64 rng(11);
  // 2 * 4 * 1500 = 12 000 random (counter, key) at the native AVX2 width, 10^4 at each other.
  CheckPhiloxAgainstRandom123<32, false>(rng, 1500);
  CheckPhiloxAgainstRandom123<32, true>(rng, 1250);
  CheckPhiloxAgainstRandom123<16, false>(rng, 2500);
  CheckPhiloxAgainstRandom123<16, true>(rng, 2500);
  CheckPhiloxAgainstRandom123<64, false>(rng, 625);
  CheckPhiloxAgainstRandom123<64, true>(rng, 625);
  // Random123's known answer (kat_vectors: counter, key all ones).
  using UV = simd::VectorTypes<32>::U64;
  simd::Pack<UV, 1> c[4];
  for (auto& w : c) w.v[0] = UV{} + 0xffffffffULL;
  draws::Philox4x32x10(c, 0xffffffff, 0xffffffff);
  EXPECT_EQ(c[0].v[0][3], 0x408f276du);
  EXPECT_EQ(c[3].v[0][0], 0x6d5451fdu);
}

// The lane-independent first rounds of one cell (CellPhiloxWords) give Random123's words of the
// counter (user, x, y, w), for random keys, cells, purposes and users (10^4 links per width).
template <std::size_t Bytes, bool kGeneric>
void CheckCellPhilox(std::mt19937_64& rng, int calls) {
  using UV = typename simd::VectorTypes<Bytes>::U64;
  constexpr std::size_t kLanes = Bytes / 8, kK = 2;
  for (int call = 0; call < calls; ++call) {
    const auto key0 = static_cast<std::uint32_t>(rng()), key1 = static_cast<std::uint32_t>(rng());
    const auto x = static_cast<std::uint32_t>(rng()), y = static_cast<std::uint32_t>(rng());
    const auto w = static_cast<std::uint32_t>(rng());
    const auto first = static_cast<std::uint32_t>(rng());
    const draws::RoundKeys<UV> keys = draws::MakeRoundKeys<UV>(key0, key1);
    simd::Pack<UV, kK> c[4];
    draws::CellPhiloxWords<kGeneric>(keys, draws::MakeCellWords(key0, key1, x, y, w),
                                     draws::UserProducts<kGeneric>(draws::Users<UV, kK>(first)), c);
    for (std::size_t k = 0; k < kK; ++k) {
      for (std::size_t l = 0; l < kLanes; ++l) {
        const std::uint32_t user = first + static_cast<std::uint32_t>(k * kLanes + l);
        const Words want = Random123Philox({user, x, y, w}, key0, key1);
        for (std::size_t i = 0; i < 4; ++i) {
          ASSERT_EQ(static_cast<std::uint32_t>(c[i].v[k][l]), want[i]) << Bytes << " bytes";
        }
      }
    }
  }
}

TEST(ChannelDrawsSimdTest, CellPhiloxMatchesRandom123) {
  std::mt19937_64 rng(12);
  CheckCellPhilox<32, false>(rng, 1250);
  CheckCellPhilox<32, true>(rng, 1250);
  CheckCellPhilox<16, false>(rng, 2500);
  CheckCellPhilox<64, false>(rng, 625);
}

// DrawLinks against the definition (Random123's words, Uniform53 as the scalar UniformOf, the
// normal as BoxMuller of one lane at the SSE2 width without intrinsics) and against DrawLink,
// for every group size 1..33 and lane position, with and without shadowing.
TEST(ChannelDrawsSimdTest, DrawLinkIsDrawLinksAtEveryLanePosition) {
  std::mt19937_64 rng(13);
  using DV = simd::VectorTypes<16>::F64;
  for (int trial = 0; trial < 12; ++trial) {
    const std::uint64_t seed = rng();
    const ChannelCell cell{static_cast<std::int32_t>(rng()), static_cast<std::int32_t>(rng()),
                           static_cast<std::int32_t>(rng() % 16777216) - 8388608};
    // Users near 2^32 in some trials: the counter's uint32 wraps.
    const auto base = static_cast<std::uint32_t>(trial % 3 == 0 ? 0xfffffff0u : rng() % 5000);
    for (std::size_t n = 1; n <= 33; ++n) {
      for (const bool shadowing : {false, true}) {
        std::vector<double> u(n, -1.0), z(n, -7.0);
        DrawLinks(seed, base, n, cell, shadowing, u.data(), z.data());
        for (std::size_t k = 0; k < n; ++k) {
          const std::uint32_t user = base + static_cast<std::uint32_t>(k);
          const LinkDraws one = DrawLink(seed, user, cell, shadowing);
          ASSERT_EQ(std::bit_cast<std::uint64_t>(u[k]), std::bit_cast<std::uint64_t>(one.u_los))
              << "n " << n << " lane " << k;
          const auto key0 = static_cast<std::uint32_t>(seed);
          const auto key1 = static_cast<std::uint32_t>(seed >> 32);
          const Words l = Random123Philox(DrawCounter(user, cell, DrawPurpose::kLos), key0, key1);
          ASSERT_EQ(u[k], UniformOf(l[0], l[1]));
          if (!shadowing) {
            ASSERT_EQ(z[k], -7.0);  // untouched
            continue;
          }
          ASSERT_EQ(std::bit_cast<std::uint64_t>(z[k]), std::bit_cast<std::uint64_t>(one.normal));
          const Words s =
              Random123Philox(DrawCounter(user, cell, DrawPurpose::kShadowing), key0, key1);
          const simd::Pack<DV, 1> u1{{DV{} + (1.0 - UniformOf(s[0], s[1]))}};
          const simd::Pack<DV, 1> u2{{DV{} + UniformOf(s[2], s[3])}};
          const simd::Pack<DV, 1> want = draws::BoxMuller(u1, u2);
          ASSERT_EQ(std::bit_cast<std::uint64_t>(z[k]), std::bit_cast<std::uint64_t>(want.v[0][0]));
        }
      }
    }
  }
}

// DrawBlock at every width and without the intrinsics: DrawLinks' bits (37 users: a tail).
template <std::size_t Bytes, std::size_t K, bool kGeneric>
void CheckBlockWidth(std::uint64_t seed, const ChannelCell& cell, std::uint32_t first,
                     const std::vector<double>& u, const std::vector<double>& z) {
  using UV = typename simd::VectorTypes<Bytes>::U64;
  constexpr std::size_t kLanes = K * Bytes / 8;
  const auto key0 = static_cast<std::uint32_t>(seed), key1 = static_cast<std::uint32_t>(seed >> 32);
  const draws::RoundKeys<UV> keys = draws::MakeRoundKeys<UV>(key0, key1);
  const draws::CellDraws<UV> c = draws::MakeCellDraws<UV>(
      keys, key0, key1, static_cast<std::uint32_t>(cell.x), static_cast<std::uint32_t>(cell.y),
      static_cast<std::uint32_t>(cell.h) << 8);
  for (std::size_t k0 = 0; k0 < u.size(); k0 += kLanes) {
    double bu[kLanes], bz[kLanes];
    draws::DrawBlock<K, true, kGeneric>(c, first + static_cast<std::uint32_t>(k0), bu, bz);
    for (std::size_t l = 0; l < kLanes && k0 + l < u.size(); ++l) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(bu[l]), std::bit_cast<std::uint64_t>(u[k0 + l]));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(bz[l]), std::bit_cast<std::uint64_t>(z[k0 + l]));
    }
  }
}

TEST(ChannelDrawsSimdTest, EveryLaneWidthGivesTheSameBits) {
  const std::uint64_t seed = 0x9e3779b97f4a7c15ULL;
  const ChannelCell cell = CellOf(1234.5, -987.0, 120.0, 50.0);
  const std::uint32_t first = 4000;
  const std::size_t n = 37;
  std::vector<double> u(n), z(n);
  DrawLinks(seed, first, n, cell, true, u.data(), z.data());
  CheckBlockWidth<16, 1, false>(seed, cell, first, u, z);
  CheckBlockWidth<16, 3, true>(seed, cell, first, u, z);
  CheckBlockWidth<32, 2, false>(seed, cell, first, u, z);
  CheckBlockWidth<32, 4, true>(seed, cell, first, u, z);
  CheckBlockWidth<64, 1, false>(seed, cell, first, u, z);
  CheckBlockWidth<64, 2, true>(seed, cell, first, u, z);
  // The tail of DrawLinks: 37 = 16 + 16 + 5 users in pieces, the same doubles.
  std::vector<double> pu(n), pz(n);
  for (const auto& [k0, m] : {std::pair<std::size_t, std::size_t>{0, 16}, {16, 16}, {32, 5}}) {
    DrawLinks(seed, first + static_cast<std::uint32_t>(k0), m, cell, true, &pu[k0], &pz[k0]);
  }
  EXPECT_EQ(pu, u);
  EXPECT_EQ(pz, z);
}

// The reference of cos(2 pi v) in long double with the same exact reduction (x = 4v - q exact),
// so that the reference is accurate to ~2^-64 relative even near the zeros.
long double CosRef(double v) {
  const double r = 4.0 * v;
  const double q = std::nearbyint(r);
  const long double x = static_cast<long double>(r - q);  // exact
  const long double a = x * (3.14159265358979323846264338327950288L / 2);
  switch (static_cast<int>(q) & 3) {
    case 0:
      return cosl(a);
    case 1:
      return -sinl(a);
    case 2:
      return -cosl(a);
    default:
      return sinl(a);
  }
}

// Points on the 2^-53 grid of the uniforms: random, and near the ends, the powers of two, the
// octant boundaries of the cosine and the ends of Ln's reduction (z = sqrt(1/2), sqrt 2).
std::vector<double> TestPoints(std::mt19937_64& rng, int random) {
  std::vector<double> v;
  for (int k = 0; k < random; ++k) v.push_back(static_cast<double>(rng() >> 11) * 0x1.0p-53);
  // (1 - c for the ends of Ln's reduction: Box-Muller's u1 = 1 - v.)
  for (double c : {0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0, 1 - 0.70710678118654752,
                   1 - 0.35355339059327376, 1 - 0.17677669529663688}) {
    for (int d = -300; d <= 300; ++d) {
      const double p = c + d * 0x1.0p-53;
      if (p >= 0.0 && p < 1.0) v.push_back(p);
    }
  }
  for (int e = 1; e <= 53; ++e) {
    for (int d = 0; d < 8; ++d) v.push_back(std::ldexp(1.0, -e) + d * 0x1.0p-53);
  }
  return v;
}

constexpr double kU = 0x1.0p-53;

TEST(ChannelDrawsSimdTest, LnCosAndBoxMullerWithinTheirBounds) {
  using DV = simd::VectorTypes<32>::F64;
  constexpr std::size_t kLanes = 4;
  std::mt19937_64 rng(14);
  const std::vector<double> points = TestPoints(rng, 1000000);
  double worst_ln = 0, worst_cos = 0, worst_bm = 0;
  for (std::size_t i = 0; i + kLanes <= points.size(); i += kLanes) {
    simd::Pack<DV, 1> v, u1, u2;
    for (std::size_t l = 0; l < kLanes; ++l) {
      v.v[0][l] = points[i + l];
      u1.v[0][l] = 1.0 - points[i + l];  // (0, 1], Box-Muller's u1
      u2.v[0][l] = points[(i + l + 7919) % points.size()];
    }
    const simd::Pack<DV, 1> ln = draws::Ln(u1), c = draws::Cos2Pi(v);
    const simd::Pack<DV, 1> bm = draws::BoxMuller(u1, u2);
    for (std::size_t l = 0; l < kLanes; ++l) {
      const long double want_ln = logl(static_cast<long double>(u1.v[0][l]));
      if (want_ln == 0) {
        ASSERT_EQ(ln.v[0][l], 0.0);
      } else {
        worst_ln = std::max(worst_ln, static_cast<double>(fabsl(ln.v[0][l] / want_ln - 1)));
      }
      const long double want_cos = CosRef(v.v[0][l]);
      if (want_cos == 0) {
        ASSERT_EQ(c.v[0][l], 0.0);
      } else {
        worst_cos = std::max(worst_cos, static_cast<double>(fabsl(c.v[0][l] / want_cos - 1)));
      }
      const long double want_bm = sqrtl(-2 * want_ln) * CosRef(u2.v[0][l]);
      if (want_bm != 0) {
        worst_bm = std::max(worst_bm, static_cast<double>(fabsl(bm.v[0][l] / want_bm - 1)));
      }
    }
  }
  EXPECT_LT(worst_ln, 6 * kU);
  EXPECT_LT(worst_cos, 4 * kU);
  EXPECT_LT(worst_bm, 9 * kU);
  // Exact values: ln 1 = 0, cos 0 = 1, cos(pi/2) = +-0, cos pi = -1.
  simd::Pack<DV, 1> special{{DV{0.0, 0.25, 0.5, 0.75}}};
  const simd::Pack<DV, 1> cs = draws::Cos2Pi(special);
  EXPECT_EQ(cs.v[0][0], 1.0);
  EXPECT_EQ(cs.v[0][1], 0.0);
  EXPECT_EQ(cs.v[0][2], -1.0);
  EXPECT_EQ(cs.v[0][3], 0.0);
  EXPECT_EQ(draws::Ln(simd::Pack<DV, 1>{{DV{} + 1.0}}).v[0][0], 0.0);
  std::printf("over %zu points: Ln %.2fu, Cos2Pi %.2fu, Box-Muller %.2fu (u = 2^-53)\n",
              points.size(), worst_ln / kU, worst_cos / kU, worst_bm / kU);
}

// A golden hash of DrawLinks' bits on fixed inputs (FNV-1a over u_los and normal of 3 seeds x 4
// cells x 50 users): every build type (Release, Debug, sanitizers, the portable build without
// -march=native) must reproduce it. To regenerate after an intended change of the draws, run
//   FWUAV_PRINT_GOLDEN=1 ./model_channel_draws_simd_test --gtest_filter='*Golden*'
TEST(ChannelDrawsSimdTest, GoldenBitHash) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (const std::uint64_t seed : {0ULL, 42ULL, 0xfedcba9876543210ULL}) {
    for (const ChannelCell& cell : {CellOf(0.0, 0.0, 100.0, 50.0), CellOf(-75.0, 1e4, 21.0, 50.0),
                                    CellOf(3e9, -3e9, 1e9, 1.0), ChannelCell{-1, 7, -3}}) {
      double u[50], z[50];
      DrawLinks(seed, 3, 50, cell, true, u, z);
      for (std::size_t k = 0; k < 50; ++k) {
        for (const double v : {u[k], z[k]}) {
          const auto b = std::bit_cast<std::uint64_t>(v);
          for (int i = 0; i < 8; ++i) {
            hash ^= (b >> (8 * i)) & 0xff;
            hash *= 1099511628211ULL;
          }
        }
      }
    }
  }
  if (std::getenv("FWUAV_PRINT_GOLDEN") != nullptr) {
    std::printf("golden draw hash 0x%016llxULL\n", static_cast<unsigned long long>(hash));
  } else {
    EXPECT_EQ(hash, 0x2c5fda00fcdc2a0bULL);
  }
}

}  // namespace
}  // namespace fwuav
