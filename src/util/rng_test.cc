#include "util/rng.h"

#include <gtest/gtest.h>

#include <vector>

namespace fwuav {
namespace {

// Golden values. The expected numbers below were computed independently of this code, by a
// 25-line Python transcription of MT19937-64 (Matsumoto & Nishimura; its first output for the
// default seed 5489 is 14514284786278117030 and its 10000th is 9981545732273789042, the values
// the C++ standard requires) and of SplitMix64. A change of any of them changes every trial,
// walk and training run of fwuav: it must be deliberate, and docs/ regenerated.

TEST(Rng, GeneratorIsTheStandardMt19937_64) {
  Rng rng;  // default seed 5489
  EXPECT_EQ(rng(), 14514284786278117030ULL);
  Rng again;
  again.discard(9999);
  EXPECT_EQ(again(), 9981545732273789042ULL);  // [rand.predef]
}

TEST(Rng, SplitMix64MatchesItsReference) {
  EXPECT_EQ(SplitMix64(0), 0xe220a8397b1dcdafULL);  // first output of SplitMix64 seeded with 0
}

TEST(Rng, DeriveSeedGoldenValues) {
  // SplitMix64(SplitMix64(SplitMix64(seed) ^ stream) ^ index)
  EXPECT_EQ(DeriveSeed(1, RngStream::kTrial, 0), 6301985355436268297ULL);
  EXPECT_EQ(DeriveSeed(7, RngStream::kRandomWalk, 3), 12322787970845588431ULL);
  EXPECT_NE(DeriveSeed(7, RngStream::kRandomWalk, 3), DeriveSeed(7, RngStream::kAgents, 3));
}

TEST(Rng, Uniform01IsTheTop53Bits) {
  Rng rng(42);
  EXPECT_EQ(Uniform01(rng), 0.755155532954539);
  EXPECT_EQ(Uniform01(rng), 0.6390313938546974);
}

TEST(Rng, UniformIndexIsModuloRejection) {
  // x % n for each draw x below 2^64 - 1 - (2^64 - 1) % n (no draw here is rejected).
  Rng rng(DeriveSeed(7, RngStream::kRandomWalk, 3));
  std::vector<std::uint64_t> six, thousand;
  for (int i = 0; i < 8; ++i) six.push_back(UniformIndex(rng, 6));
  for (int i = 0; i < 4; ++i) thousand.push_back(UniformIndex(rng, 1000));
  EXPECT_EQ(six, (std::vector<std::uint64_t>{1, 2, 1, 4, 2, 5, 4, 3}));
  EXPECT_EQ(thousand, (std::vector<std::uint64_t>{933, 102, 232, 82}));
}

TEST(Rng, UniformIndexEdgeCases) {
  Rng rng(3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(UniformIndex(rng, 1), 0u);
  const std::uint64_t big = (1ULL << 63) + 12345;  // rejects almost half of the draws
  for (int i = 0; i < 100; ++i) EXPECT_LT(UniformIndex(rng, big), big);
}

}  // namespace
}  // namespace fwuav
