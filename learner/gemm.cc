#include "learner/gemm.h"

#include <algorithm>
#include <array>
#include <utility>

#include <Eigen/Core>

#include "common/check.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace hbf {
namespace {

#if defined(__AVX512F__)

constexpr int kLanes = 16;       // floats per 512-bit vector
constexpr int kMr = 3 * kLanes;  // rows of the register tile
constexpr int kNr = 8;           // columns of the register tile
constexpr int kKc = 384;         // depth of a packed block
constexpr int kMc = 4 * kMr;     // rows of a packed A block (L2)
constexpr int kNc = 256;         // columns of a packed B block

// Tile of MV vectors (16 rows each; the last masked by `last`) by NR
// columns: C[tile] (+)= Apanel * Bpanel over depth kc. Apanel holds MV * 16
// floats per depth step, `a_step` floats apart (a packed panel, or A itself
// when it is not transposed), Bpanel NR floats.
template <int MV, int NR>
void Tile(int kc, const float* __restrict a, long a_step,
          const float* __restrict b, float* c, int ldc, __mmask16 last,
          bool accumulate) {
  __m512 acc[MV][NR];
#pragma GCC unroll 8
  for (int j = 0; j < NR; ++j) {
#pragma GCC unroll 3
    for (int v = 0; v < MV; ++v) acc[v][j] = _mm512_setzero_ps();
  }
  for (int p = 0; p < kc; ++p) {
    __m512 av[MV];
#pragma GCC unroll 3
    for (int v = 0; v < MV; ++v) {
      av[v] = v == MV - 1 ? _mm512_maskz_loadu_ps(last, a + v * kLanes)
                          : _mm512_loadu_ps(a + v * kLanes);
    }
#pragma GCC unroll 8
    for (int j = 0; j < NR; ++j) {
      const __m512 bj = _mm512_set1_ps(b[j]);
#pragma GCC unroll 3
      for (int v = 0; v < MV; ++v) {
        acc[v][j] = _mm512_fmadd_ps(av[v], bj, acc[v][j]);
      }
    }
    a += a_step;
    b += NR;
  }
#pragma GCC unroll 8
  for (int j = 0; j < NR; ++j) {
    float* cj = c + static_cast<long>(j) * ldc;
#pragma GCC unroll 3
    for (int v = 0; v < MV; ++v) {
      const __mmask16 mask = v == MV - 1 ? last : __mmask16(0xFFFF);
      __m512 r = acc[v][j];
      if (accumulate) {
        r = _mm512_add_ps(r, _mm512_maskz_loadu_ps(mask, cj + v * kLanes));
      }
      _mm512_mask_storeu_ps(cj + v * kLanes, mask, r);
    }
  }
}

using TileFn = void (*)(int, const float*, long, const float*, float*, int,
                        __mmask16, bool);

template <int MV, int... NRs>
constexpr std::array<TileFn, sizeof...(NRs)> TileRow(
    std::integer_sequence<int, NRs...>) {
  return {&Tile<MV, NRs + 1>...};
}

TileFn FindTile(int vectors, int cols) {
  static constexpr auto kTiles1 =
      TileRow<1>(std::make_integer_sequence<int, kNr>());
  static constexpr auto kTiles2 =
      TileRow<2>(std::make_integer_sequence<int, kNr>());
  static constexpr auto kTiles3 =
      TileRow<3>(std::make_integer_sequence<int, kNr>());
  const auto& row = vectors == 1 ? kTiles1 : vectors == 2 ? kTiles2 : kTiles3;
  return row[cols - 1];
}

// In-register transpose of the 16 x 16 block whose rows are r[0..15].
inline void Transpose16(__m512 r[kLanes]) {
  __m512 t[kLanes];
  for (int q = 0; q < kLanes; q += 2) {
    t[q] = _mm512_unpacklo_ps(r[q], r[q + 1]);
    t[q + 1] = _mm512_unpackhi_ps(r[q], r[q + 1]);
  }
  for (int q = 0; q < kLanes; q += 4) {
    const __m512d a0 = _mm512_castps_pd(t[q]), a1 = _mm512_castps_pd(t[q + 1]);
    const __m512d a2 = _mm512_castps_pd(t[q + 2]),
                  a3 = _mm512_castps_pd(t[q + 3]);
    r[q] = _mm512_castpd_ps(_mm512_unpacklo_pd(a0, a2));
    r[q + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(a0, a2));
    r[q + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(a1, a3));
    r[q + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(a1, a3));
  }
  for (int h = 0; h < kLanes; h += 8) {
    for (int q = 0; q < 4; ++q) {
      t[h + q] = _mm512_shuffle_f32x4(r[h + q], r[h + q + 4], 0x88);
      t[h + q + 4] = _mm512_shuffle_f32x4(r[h + q], r[h + q + 4], 0xdd);
    }
  }
  for (int q = 0; q < 8; ++q) {
    r[q] = _mm512_shuffle_f32x4(t[q], t[q + 8], 0x88);
    r[q + 8] = _mm512_shuffle_f32x4(t[q], t[q + 8], 0xdd);
  }
}

// Height of the next row panel when `rows` remain: whole 48-row tiles, but
// a remainder of up to 16 rows is merged with the tile before it into two
// 32-row tiles (16 accumulators each rather than a lone 8-accumulator one).
inline int PanelRows(int rows) {
  return rows > kMr + kLanes ? kMr : rows > kMr ? 2 * kLanes : rows;
}

// Packs rows [i0, i0 + rows) x depth [p0, p0 + kc) of op(A) into panels of
// kMr rows (the last one padded with zeros to whole vectors).
void PackA(const float* a, int lda, bool trans, int i0, int rows, int p0,
           int kc, float* out) {
  for (int r0 = 0; r0 < rows;) {
    const int h = PanelRows(rows - r0);
    const int width = (h + kLanes - 1) / kLanes * kLanes;
    if (!trans) {
      // op(A)(i, p) = a[i + p lda]: columns are contiguous.
      for (int p = 0; p < kc; ++p) {
        const float* src = a + (i0 + r0) + static_cast<long>(p0 + p) * lda;
        float* dst = out + p * width;
        int i = 0;
        for (; i < h; ++i) dst[i] = src[i];
        for (; i < width; ++i) dst[i] = 0.0f;
      }
    } else {
      // op(A)(i, p) = a[p + i lda]: rows of op(A) are contiguous; whole
      // 16 x 16 blocks are transposed in registers.
      const float* rows0 = a + p0 + static_cast<long>(i0 + r0) * lda;
      int i = 0;
      for (; i + kLanes <= h; i += kLanes) {
        int p = 0;
        for (; p + kLanes <= kc; p += kLanes) {
          __m512 r[kLanes];
          for (int q = 0; q < kLanes; ++q) {
            r[q] = _mm512_loadu_ps(rows0 + static_cast<long>(i + q) * lda + p);
          }
          Transpose16(r);
          for (int q = 0; q < kLanes; ++q) {
            _mm512_store_ps(out + (p + q) * width + i, r[q]);
          }
        }
        for (; p < kc; ++p) {
          for (int q = 0; q < kLanes; ++q) {
            out[p * width + i + q] = rows0[static_cast<long>(i + q) * lda + p];
          }
        }
      }
      for (; i < h; ++i) {
        const float* src = rows0 + static_cast<long>(i) * lda;
        for (int p = 0; p < kc; ++p) out[p * width + i] = src[p];
      }
      for (i = h; i < width; ++i) {
        for (int p = 0; p < kc; ++p) out[p * width + i] = 0.0f;
      }
    }
    out += static_cast<long>(width) * kc;
    r0 += h;
  }
}

// Packs depth [p0, p0 + kc) x columns [j0, j0 + cols) of op(B) into panels
// of kNr columns (the last one narrower, not padded).
void PackB(const float* b, int ldb, bool trans, int j0, int cols, int p0,
           int kc, float* out) {
  for (int c0 = 0; c0 < cols; c0 += kNr) {
    const int w = std::min(kNr, cols - c0);
    if (!trans) {
      // op(B)(p, j) = b[p + j ldb].
      for (int j = 0; j < w; ++j) {
        const float* src = b + p0 + static_cast<long>(j0 + c0 + j) * ldb;
        for (int p = 0; p < kc; ++p) out[p * w + j] = src[p];
      }
    } else {
      // op(B)(p, j) = b[j + p ldb].
      for (int p = 0; p < kc; ++p) {
        const float* src = b + (j0 + c0) + static_cast<long>(p0 + p) * ldb;
        for (int j = 0; j < w; ++j) out[p * w + j] = src[j];
      }
    }
    out += static_cast<long>(w) * kc;
  }
}

void NativeGemm(int m, int n, int k, const float* a, int lda, bool trans_a,
                const float* b, int ldb, bool trans_b, float* c, int ldc,
                bool accumulate) {
  alignas(64) float packed_a[kMc * kKc];
  alignas(64) float packed_b[kKc * kNc];
  for (int p0 = 0; p0 < k; p0 += kKc) {
    const int kc = std::min(kKc, k - p0);
    const bool acc = accumulate || p0 > 0;
    for (int j0 = 0; j0 < n; j0 += kNc) {
      const int nc = std::min(kNc, n - j0);
      PackB(b, ldb, trans_b, j0, nc, p0, kc, packed_b);
      // Transposed A is packed in blocks of at most kMc rows, split evenly
      // (whole vectors); A read in place needs no blocks.
      const int blocks = trans_a ? (m + kMc - 1) / kMc : 1;
      const int block_rows =
          ((m + blocks - 1) / blocks + kLanes - 1) / kLanes * kLanes;
      for (int i0 = 0; i0 < m; i0 += block_rows) {
        const int mc = std::min(block_rows, m - i0);
        // A not transposed is read in place (48 contiguous rows per depth
        // step); transposed, it is packed.
        if (trans_a) PackA(a, lda, trans_a, i0, mc, p0, kc, packed_a);
        // B panel (kc x 8) stays in L1 while the A block streams past it.
        const float* bp = packed_b;
        for (int c0 = 0; c0 < nc; c0 += kNr) {
          const int w = std::min(kNr, nc - c0);
          const float* ap = packed_a;
          const float* a_direct = a + i0 + static_cast<long>(p0) * lda;
          for (int r0 = 0; r0 < mc;) {
            const int h = PanelRows(mc - r0);
            const int vectors = (h + kLanes - 1) / kLanes;
            const int tail = h - (vectors - 1) * kLanes;
            const __mmask16 last = static_cast<__mmask16>((1u << tail) - 1u);
            FindTile(vectors, w)(
                kc, trans_a ? ap : a_direct + r0,
                trans_a ? static_cast<long>(vectors) * kLanes : lda, bp,
                c + (i0 + r0) + static_cast<long>(j0 + c0) * ldc, ldc, last,
                acc);
            ap += static_cast<long>(vectors) * kLanes * kc;
            r0 += h;
          }
          bp += static_cast<long>(w) * kc;
        }
      }
    }
  }
}

#endif  // __AVX512F__

[[maybe_unused]] void EigenGemm(int m, int n, int k, const float* a, int lda,
                                bool trans_a, const float* b, int ldb,
                                bool trans_b, float* c, int ldc,
                                bool accumulate) {
  using Map = Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>>;
  const Map ma(a, trans_a ? k : m, trans_a ? m : k, Eigen::OuterStride<>(lda));
  const Map mb(b, trans_b ? n : k, trans_b ? k : n, Eigen::OuterStride<>(ldb));
  Eigen::Map<Eigen::MatrixXf, 0, Eigen::OuterStride<>> mc(
      c, m, n, Eigen::OuterStride<>(ldc));
  if (!accumulate) mc.setZero();
  if (trans_a && trans_b) {
    mc.noalias() += ma.transpose() * mb.transpose();
  } else if (trans_a) {
    mc.noalias() += ma.transpose() * mb;
  } else if (trans_b) {
    mc.noalias() += ma * mb.transpose();
  } else {
    mc.noalias() += ma * mb;
  }
}

}  // namespace

bool GemmIsNative() {
#if defined(__AVX512F__)
  return true;
#else
  return false;
#endif
}

void Gemm(int m, int n, int k, const float* a, int lda, bool trans_a,
          const float* b, int ldb, bool trans_b, float* c, int ldc,
          bool accumulate) {
  HBF_CHECK(m >= 0 && n >= 0 && k >= 0);
  if (m == 0 || n == 0) return;
  if (k == 0) {
    if (!accumulate) {
      for (int j = 0; j < n; ++j) {
        std::fill(c + static_cast<long>(j) * ldc,
                  c + static_cast<long>(j) * ldc + m, 0.0f);
      }
    }
    return;
  }
#if defined(__AVX512F__)
  // Thin products (the critic's 1-wide output, a few actions, batch 1) are
  // Eigen's: its matrix-vector kernels beat a 16-row tile there.
  if (m < kLanes || n < 4) {
    EigenGemm(m, n, k, a, lda, trans_a, b, ldb, trans_b, c, ldc, accumulate);
    return;
  }
  NativeGemm(m, n, k, a, lda, trans_a, b, ldb, trans_b, c, ldc, accumulate);
#else
  EigenGemm(m, n, k, a, lda, trans_a, b, ldb, trans_b, c, ldc, accumulate);
#endif
}

}  // namespace hbf
