#include "nn/gemm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace fwuav {
namespace {

std::vector<float> RandomVector(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

// Reference products in double, straight from the definitions.
struct Shape {
  int m, n, k;
};

class GemmTest : public ::testing::TestWithParam<std::tuple<Shape, bool>> {
 protected:
  void SetUp() override { SetNativeKernelsEnabled(std::get<1>(GetParam())); }
  void TearDown() override { SetNativeKernelsEnabled(true); }
};

// Float sums of k <= 1000 products of values in [-1, 1]: |error| <= ~k·2⁻²⁴·|terms| ≈ 1e-4.
constexpr double kTolerance = 2e-4;

TEST_P(GemmTest, BiasActMatchesReference) {
  const auto [s, native] = GetParam();
  std::mt19937_64 rng(1);
  const int lda = s.m + 3, ldb = s.k + 1, ldc = s.m + 2;  // leading dimensions > rows
  auto a = RandomVector(static_cast<std::size_t>(lda) * s.k, rng);
  auto b = RandomVector(static_cast<std::size_t>(ldb) * s.n, rng);
  auto bias = RandomVector(s.m, rng);
  for (bool relu : {false, true}) {
    for (bool with_bias : {false, true}) {
      std::vector<float> c(static_cast<std::size_t>(ldc) * s.n, 42.0f);
      MatMulBiasAct<float>(s.m, s.n, s.k, a.data(), lda, b.data(), ldb,
                           with_bias ? bias.data() : nullptr, relu, c.data(), ldc);
      for (int j = 0; j < s.n; ++j) {
        for (int i = 0; i < s.m; ++i) {
          double want = with_bias ? bias[i] : 0.0;
          for (int p = 0; p < s.k; ++p) want += double{a[p * lda + i]} * b[j * ldb + p];
          if (relu) want = std::max(want, 0.0);
          ASSERT_NEAR(c[j * ldc + i], want, kTolerance) << i << "," << j;
        }
        for (int i = s.m; i < ldc; ++i) ASSERT_EQ(c[j * ldc + i], 42.0f);  // padding untouched
      }
    }
  }
}

TEST_P(GemmTest, TransAMaskedMatchesReference) {
  const auto [s, native] = GetParam();
  std::mt19937_64 rng(2);
  // C[m x n] = (acc ? C : 0) + A[k x m]ᵀ B[k x n], masked by mask > 0.
  const int lda = s.k + 1, ldb = s.k + 2, ldc = s.m, ldm = s.m + 5;
  auto a = RandomVector(static_cast<std::size_t>(lda) * s.m, rng);
  auto b = RandomVector(static_cast<std::size_t>(ldb) * s.n, rng);
  auto mask = RandomVector(static_cast<std::size_t>(ldm) * s.n, rng);
  auto c0 = RandomVector(static_cast<std::size_t>(ldc) * s.n, rng);
  for (bool accumulate : {false, true}) {
    for (bool masked : {false, true}) {
      std::vector<float> c = c0;
      MatMulTransAMasked<float>(s.m, s.n, s.k, a.data(), lda, b.data(), ldb,
                                masked ? mask.data() : nullptr, ldm, accumulate, c.data(), ldc);
      for (int j = 0; j < s.n; ++j) {
        for (int i = 0; i < s.m; ++i) {
          double want = accumulate ? c0[j * ldc + i] : 0.0;
          for (int p = 0; p < s.k; ++p) want += double{a[i * lda + p]} * b[j * ldb + p];
          if (masked && !(mask[j * ldm + i] > 0)) want = 0;
          ASSERT_NEAR(c[j * ldc + i], want, kTolerance) << i << "," << j;
        }
      }
    }
  }
}

TEST_P(GemmTest, TransBMatchesReference) {
  const auto [s, native] = GetParam();
  std::mt19937_64 rng(3);
  // C[m x k] = A[m x n] B[k x n]ᵀ (reduction over n).
  const int lda = s.m + 1, ldb = s.k + 3, ldc = s.m + 4;
  auto a = RandomVector(static_cast<std::size_t>(lda) * s.n, rng);
  auto b = RandomVector(static_cast<std::size_t>(ldb) * s.n, rng);
  std::vector<float> c(static_cast<std::size_t>(ldc) * s.k, 42.0f);
  MatMulTransB<float>(s.m, s.k, s.n, a.data(), lda, b.data(), ldb, c.data(), ldc);
  for (int q = 0; q < s.k; ++q) {
    for (int i = 0; i < s.m; ++i) {
      double want = 0;
      for (int j = 0; j < s.n; ++j) want += double{a[j * lda + i]} * b[j * ldb + q];
      ASSERT_NEAR(c[q * ldc + i], want, kTolerance * 4) << i << "," << q;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, GemmTest,
                         ::testing::Combine(::testing::Values(Shape{64, 1000, 64}, Shape{64, 7, 64},
                                                              Shape{128, 13, 64}, Shape{48, 100, 5},
                                                              Shape{16, 1, 1}, Shape{5, 33, 64},
                                                              Shape{1, 20, 64}, Shape{80, 97, 130}),
                                            ::testing::Bool()));

TEST(GemmSwitch, NativeKernelsFollowTheSwitch) {
  SetNativeKernelsEnabled(false);
  EXPECT_FALSE(NativeKernelsEnabled());
  SetNativeKernelsEnabled(true);
  EXPECT_EQ(NativeKernelsEnabled(), NativeKernelsCompiled());
}

}  // namespace
}  // namespace fwuav
