#include "nn/gemm.h"

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <type_traits>

#if defined(__AVX512F__)
#include <immintrin.h>
#define FWUAV_NN_HAVE_AVX512 1
#else
#define FWUAV_NN_HAVE_AVX512 0
#endif

namespace fwuav {
namespace {

std::atomic<bool> native_kernels_enabled{true};

template <typename Scalar>
using ColMajor = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;
template <typename Scalar>
using ConstMap = Eigen::Map<const ColMajor<Scalar>, 0, Eigen::OuterStride<>>;
template <typename Scalar>
using MutMap = Eigen::Map<ColMajor<Scalar>, 0, Eigen::OuterStride<>>;

// ---------------------------------------------------------------------------------------------
// Eigen reference path (any scalar, any shape).

template <typename Scalar>
void EigenMatMulBiasAct(int m, int n, int k, const Scalar* a, int lda, const Scalar* b, int ldb,
                        const Scalar* bias, bool relu, Scalar* c, int ldc) {
  ConstMap<Scalar> A(a, m, k, Eigen::OuterStride<>(lda));
  ConstMap<Scalar> B(b, k, n, Eigen::OuterStride<>(ldb));
  MutMap<Scalar> C(c, m, n, Eigen::OuterStride<>(ldc));
  C.noalias() = A * B;
  if (bias != nullptr) {
    C.colwise() += Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(bias, m);
  }
  if (relu) C = C.cwiseMax(Scalar(0));
}

template <typename Scalar>
void EigenMatMulTransAMasked(int m, int n, int k, const Scalar* a, int lda, const Scalar* b,
                             int ldb, const Scalar* mask, int ldmask, bool accumulate, Scalar* c,
                             int ldc) {
  ConstMap<Scalar> A(a, k, m, Eigen::OuterStride<>(lda));
  ConstMap<Scalar> B(b, k, n, Eigen::OuterStride<>(ldb));
  MutMap<Scalar> C(c, m, n, Eigen::OuterStride<>(ldc));
  if (accumulate) {
    C.noalias() += A.transpose() * B;
  } else {
    C.noalias() = A.transpose() * B;
  }
  if (mask != nullptr) {
    ConstMap<Scalar> M(mask, m, n, Eigen::OuterStride<>(ldmask));
    C = (M.array() > Scalar(0)).select(C, Scalar(0));
  }
}

template <typename Scalar>
void EigenMatMulTransB(int m, int k, int n, const Scalar* a, int lda, const Scalar* b, int ldb,
                       Scalar* c, int ldc, bool accumulate) {
  ConstMap<Scalar> A(a, m, n, Eigen::OuterStride<>(lda));
  ConstMap<Scalar> B(b, k, n, Eigen::OuterStride<>(ldb));
  MutMap<Scalar> C(c, m, k, Eigen::OuterStride<>(ldc));
  if (accumulate) {
    C.noalias() += A * B.transpose();
  } else {
    C.noalias() = A * B.transpose();
  }
}

#if FWUAV_NN_HAVE_AVX512
// ---------------------------------------------------------------------------------------------
// AVX-512 path. One tile is C[16·MV rows x NR cols] = Σ_p A(:, p) · B(p, j), accumulated in
// MV x NR zmm registers: per p, MV vector loads of A's column and NR broadcasts of B's entries.
// B(p, j) lives at b[p * bsp + j * bsj], which covers both B (bsp = 1) and Bᵀ (bsj = 1).
// With 64 x 6 tiles: 24 accumulators + 4 A registers, 24 FMAs per 10 loads.

constexpr int kTileCols = 6;

enum class Init { kZero, kBias, kAccumulate };

// Loads / stores of row vector i of a tile: the last one (i == MV - 1) is masked to `tail`
// rows when kTail, so that any row count works (the value head has 1 row, the advantage head 5).
template <bool kMasked>
inline __m512 Load(const float* p, __mmask16 m) {
  if constexpr (kMasked) {
    return _mm512_maskz_loadu_ps(m, p);
  } else {
    return _mm512_loadu_ps(p);
  }
}
template <bool kMasked>
inline void Store(float* p, __m512 v, __mmask16 m) {
  if constexpr (kMasked) {
    _mm512_mask_storeu_ps(p, m, v);
  } else {
    _mm512_storeu_ps(p, v);
  }
}

template <int MV, int NR, bool kTail>
inline void Tile(int k, const float* __restrict a, int lda, const float* __restrict b, int bsp,
                 int bsj, Init init, const float* __restrict bias, bool relu,
                 const float* __restrict mask, int ldmask, float* __restrict c, int ldc,
                 __mmask16 tail) {
  constexpr int L = MV - 1;  // the possibly masked vector
  __m512 acc[MV][NR];
#pragma GCC unroll 8
  for (int j = 0; j < NR; ++j) {
#pragma GCC unroll 4
    for (int i = 0; i < L; ++i) {
      if (init == Init::kAccumulate) {
        acc[i][j] = _mm512_loadu_ps(c + j * ldc + 16 * i);
      } else if (init == Init::kBias) {
        acc[i][j] = _mm512_loadu_ps(bias + 16 * i);
      } else {
        acc[i][j] = _mm512_setzero_ps();
      }
    }
    if (init == Init::kAccumulate) {
      acc[L][j] = Load<kTail>(c + j * ldc + 16 * L, tail);
    } else if (init == Init::kBias) {
      acc[L][j] = Load<kTail>(bias + 16 * L, tail);
    } else {
      acc[L][j] = _mm512_setzero_ps();
    }
  }
  for (int p = 0; p < k; ++p) {
    __m512 av[MV];
#pragma GCC unroll 4
    for (int i = 0; i < L; ++i) av[i] = _mm512_loadu_ps(a + p * lda + 16 * i);
    av[L] = Load<kTail>(a + p * lda + 16 * L, tail);
    const float* bp = b + p * bsp;
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
      const __m512 bv = _mm512_set1_ps(bp[j * bsj]);
#pragma GCC unroll 4
      for (int i = 0; i < MV; ++i) acc[i][j] = _mm512_fmadd_ps(av[i], bv, acc[i][j]);
    }
  }
  const __m512 zero = _mm512_setzero_ps();
#pragma GCC unroll 8
  for (int j = 0; j < NR; ++j) {
#pragma GCC unroll 4
    for (int i = 0; i < MV; ++i) {
      const bool masked = kTail && i == L;
      __m512 v = acc[i][j];
      if (relu) v = _mm512_max_ps(v, zero);
      if (mask != nullptr) {
        const __m512 mv = masked ? Load<kTail>(mask + j * ldmask + 16 * i, tail)
                                 : _mm512_loadu_ps(mask + j * ldmask + 16 * i);
        v = _mm512_maskz_mov_ps(_mm512_cmp_ps_mask(mv, zero, _CMP_GT_OQ), v);
      }
      if (masked) {
        Store<kTail>(c + j * ldc + 16 * i, v, tail);
      } else {
        _mm512_storeu_ps(c + j * ldc + 16 * i, v);
      }
    }
  }
}

// Column blocks of one row block (16·MV rows, the last vector masked to `tail` if kTail) for
// columns [0, n).
template <int MV, bool kTail>
void RowBlock(int n, int k, const float* a, int lda, const float* b, int bsp, int bsj, Init init,
              const float* bias, bool relu, const float* mask, int ldmask, float* c, int ldc,
              __mmask16 tail) {
  int j = 0;
  for (; j + kTileCols <= n; j += kTileCols) {
    Tile<MV, kTileCols, kTail>(k, a, lda, b + j * bsj, bsp, bsj, init, bias, relu,
                               mask ? mask + j * ldmask : nullptr, ldmask, c + j * ldc, ldc, tail);
  }
  const float* bj = b + j * bsj;
  const float* mj = mask ? mask + j * ldmask : nullptr;
  float* cj = c + j * ldc;
#define FWUAV_TILE(NR) \
  Tile<MV, NR, kTail>(k, a, lda, bj, bsp, bsj, init, bias, relu, mj, ldmask, cj, ldc, tail)
  switch (n - j) {
    case 5:
      FWUAV_TILE(5);
      break;
    case 4:
      FWUAV_TILE(4);
      break;
    case 3:
      FWUAV_TILE(3);
      break;
    case 2:
      FWUAV_TILE(2);
      break;
    case 1:
      FWUAV_TILE(1);
      break;
    default:
      break;
  }
#undef FWUAV_TILE
}

// C[m x n] = Σ_p A(:, p) B(p, :): row blocks of 64, then the remainder in 1–4 vectors with the
// last one masked.
void NativeProduct(int m, int n, int k, const float* a, int lda, const float* b, int bsp, int bsj,
                   Init init, const float* bias, bool relu, const float* mask, int ldmask, float* c,
                   int ldc) {
  for (int r = 0; r < m; r += 64) {
    const int rows = std::min(64, m - r);
    const int vectors = (rows + 15) / 16;
    const bool tail = rows % 16 != 0;
    const __mmask16 tail_mask = static_cast<__mmask16>((1u << (rows % 16)) - 1u);
    const float* ar = a + r;
    const float* biasr = bias ? bias + r : nullptr;
    const float* maskr = mask ? mask + r : nullptr;
    float* cr = c + r;
#define FWUAV_ROWS(MV, TAIL)                                                                \
  RowBlock<MV, TAIL>(n, k, ar, lda, b, bsp, bsj, init, biasr, relu, maskr, ldmask, cr, ldc, \
                     tail_mask)
    switch (vectors * 2 + (tail ? 1 : 0)) {
      case 8:
        FWUAV_ROWS(4, false);
        break;
      case 9:
        FWUAV_ROWS(4, true);
        break;
      case 6:
        FWUAV_ROWS(3, false);
        break;
      case 7:
        FWUAV_ROWS(3, true);
        break;
      case 4:
        FWUAV_ROWS(2, false);
        break;
      case 5:
        FWUAV_ROWS(2, true);
        break;
      case 2:
        FWUAV_ROWS(1, false);
        break;
      default:
        FWUAV_ROWS(1, true);
        break;
    }
#undef FWUAV_ROWS
  }
}

// Forward products stream B and C in column chunks so that a chunk's B stays in L1 while every
// row block uses it.
constexpr int kColumnChunk = 96;
// Transposed A panels up to this many floats are built on the stack (128 x 128 = 64 KiB).
constexpr int kMaxStackPanel = 128 * 128;
// Weight-gradient products reduce over the batch in chunks of this many columns.
constexpr int kReductionChunk = 64;

bool UseNative() { return native_kernels_enabled.load(std::memory_order_relaxed); }
#endif  // FWUAV_NN_HAVE_AVX512

}  // namespace

void SetNativeKernelsEnabled(bool enabled) { native_kernels_enabled.store(enabled); }
bool NativeKernelsEnabled() { return FWUAV_NN_HAVE_AVX512 && native_kernels_enabled.load(); }
bool NativeKernelsCompiled() { return FWUAV_NN_HAVE_AVX512; }

template <typename Scalar>
void MatMulBiasAct(int m, int n, int k, const Scalar* a, int lda, const Scalar* b, int ldb,
                   const Scalar* bias, bool relu, Scalar* c, int ldc) {
  if (m <= 0 || n <= 0) return;
#if FWUAV_NN_HAVE_AVX512
  if constexpr (std::is_same_v<Scalar, float>) {
    if (UseNative()) {
      const Init init = bias ? Init::kBias : Init::kZero;
      for (int j = 0; j < n; j += kColumnChunk) {
        const int nc = std::min(kColumnChunk, n - j);
        NativeProduct(m, nc, k, a, lda, b + static_cast<long>(j) * ldb, 1, ldb, init, bias, relu,
                      nullptr, 0, c + static_cast<long>(j) * ldc, ldc);
      }
      return;
    }
  }
#endif
  EigenMatMulBiasAct(m, n, k, a, lda, b, ldb, bias, relu, c, ldc);
}

template <typename Scalar>
void MatMulTransAMasked(int m, int n, int k, const Scalar* a, int lda, const Scalar* b, int ldb,
                        const Scalar* mask, int ldmask, bool accumulate, Scalar* c, int ldc) {
  if (m <= 0 || n <= 0) return;
#if FWUAV_NN_HAVE_AVX512
  if constexpr (std::is_same_v<Scalar, float>) {
    if (UseNative() && m * k <= kMaxStackPanel) {
      // Aᵀ (m x k, column-major, leading dimension m) on the stack.
      alignas(64) float at[kMaxStackPanel];
      for (int p = 0; p < k; ++p) {
        for (int i = 0; i < m; ++i) at[p * m + i] = a[i * lda + p];
      }
      for (int j = 0; j < n; j += kColumnChunk) {
        const int nc = std::min(kColumnChunk, n - j);
        NativeProduct(m, nc, k, at, m, b + static_cast<long>(j) * ldb, 1, ldb,
                      accumulate ? Init::kAccumulate : Init::kZero, nullptr, false,
                      mask ? mask + static_cast<long>(j) * ldmask : nullptr, ldmask,
                      c + static_cast<long>(j) * ldc, ldc);
      }
      return;
    }
  }
#endif
  EigenMatMulTransAMasked(m, n, k, a, lda, b, ldb, mask, ldmask, accumulate, c, ldc);
}

template <typename Scalar>
void MatMulTransB(int m, int k, int n, const Scalar* a, int lda, const Scalar* b, int ldb,
                  Scalar* c, int ldc, bool accumulate) {
  if (m <= 0 || k <= 0) return;
#if FWUAV_NN_HAVE_AVX512
  if constexpr (std::is_same_v<Scalar, float>) {
    if (UseNative()) {
      if (n <= 0) {
        if (!accumulate) MutMap<float>(c, m, k, Eigen::OuterStride<>(ldc)).setZero();
        return;
      }
      // C(:, q) = Σ_j A(:, j) B(q, j): reduction index j steps A by lda and B by ldb; output
      // column q steps B by 1.
      for (int j = 0; j < n; j += kReductionChunk) {
        const int nc = std::min(kReductionChunk, n - j);
        NativeProduct(m, k, nc, a + static_cast<long>(j) * lda, lda, b + static_cast<long>(j) * ldb,
                      ldb, 1, (j == 0 && !accumulate) ? Init::kZero : Init::kAccumulate, nullptr,
                      false, nullptr, 0, c, ldc);
      }
      return;
    }
  }
#endif
  EigenMatMulTransB(m, k, n, a, lda, b, ldb, c, ldc, accumulate);
}

template void MatMulBiasAct<float>(int, int, int, const float*, int, const float*, int,
                                   const float*, bool, float*, int);
template void MatMulBiasAct<double>(int, int, int, const double*, int, const double*, int,
                                    const double*, bool, double*, int);
template void MatMulTransAMasked<float>(int, int, int, const float*, int, const float*, int,
                                        const float*, int, bool, float*, int);
template void MatMulTransAMasked<double>(int, int, int, const double*, int, const double*, int,
                                         const double*, int, bool, double*, int);
template void MatMulTransB<float>(int, int, int, const float*, int, const float*, int, float*, int,
                                  bool);
template void MatMulTransB<double>(int, int, int, const double*, int, const double*, int, double*,
                                   int, bool);

}  // namespace fwuav
