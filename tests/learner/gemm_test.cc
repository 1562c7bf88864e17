#include "learner/gemm.h"

#include <cmath>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "common/random.h"

namespace hbf {
namespace {

struct Case {
  int m, n, k;
};

// Column-major matrix with leading dimension rows + pad, random entries.
std::vector<float> Random(int rows, int cols, int ld, Rng* rng) {
  std::vector<float> v(static_cast<size_t>(ld) * cols, 1e30f);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) v[i + j * ld] = float(rng->Uniform(-1, 1));
  }
  return v;
}

class GemmTest : public ::testing::TestWithParam<std::tuple<Case, int>> {};

// Every transpose combination, with and without accumulation and with
// padded leading dimensions, against a double-precision reference; the
// padding of C must stay untouched.
TEST_P(GemmTest, MatchesReference) {
  const Case s = std::get<0>(GetParam());
  const int variant = std::get<1>(GetParam());
  const bool trans_a = variant & 1, trans_b = variant & 2,
             accumulate = variant & 4;
  Rng rng(7 + variant);
  const int a_rows = trans_a ? s.k : s.m, a_cols = trans_a ? s.m : s.k;
  const int b_rows = trans_b ? s.n : s.k, b_cols = trans_b ? s.k : s.n;
  const int lda = a_rows + 3, ldb = b_rows + 1, ldc = s.m + 5;
  const std::vector<float> a = Random(a_rows, a_cols, lda, &rng);
  const std::vector<float> b = Random(b_rows, b_cols, ldb, &rng);
  std::vector<float> c = Random(s.m, s.n, ldc, &rng);
  const std::vector<float> c0 = c;
  Gemm(s.m, s.n, s.k, a.data(), lda, trans_a, b.data(), ldb, trans_b, c.data(),
       ldc, accumulate);
  for (int j = 0; j < s.n; ++j) {
    for (int i = 0; i < s.m; ++i) {
      double sum = accumulate ? c0[i + j * ldc] : 0.0;
      for (int p = 0; p < s.k; ++p) {
        const double x = trans_a ? a[p + i * lda] : a[i + p * lda];
        const double y = trans_b ? b[j + p * ldb] : b[p + j * ldb];
        sum += x * y;
      }
      ASSERT_NEAR(c[i + j * ldc], sum, 2e-6 * (s.k + 1))
          << "at (" << i << ", " << j << ")";
    }
    for (int i = s.m; i < ldc; ++i) {
      ASSERT_EQ(c[i + j * ldc], c0[i + j * ldc]) << "padding row " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, GemmTest,
    ::testing::Combine(
        // Ragged edges in every dimension; m > 192, n > 256 and k > 384
        // cross the packing blocks; thin shapes take Eigen's path.
        ::testing::Values(Case{300, 64, 400}, Case{400, 23, 64}, Case{17, 9, 5},
                          Case{49, 13, 1}, Case{250, 270, 390}, Case{6, 64, 30},
                          Case{1, 16, 30}, Case{33, 1, 7}, Case{16, 4, 3}),
        ::testing::Range(0, 8)));

TEST(GemmTest, EmptyDepthClearsOrKeeps) {
  std::vector<float> c(6, 2.0f);
  Gemm(2, 3, 0, nullptr, 2, false, nullptr, 1, false, c.data(), 2, true);
  for (float x : c) EXPECT_EQ(x, 2.0f);
  Gemm(2, 3, 0, nullptr, 2, false, nullptr, 1, false, c.data(), 2, false);
  for (float x : c) EXPECT_EQ(x, 0.0f);
}

TEST(GemmTest, ReportsKernel) {
#if defined(__AVX512F__)
  EXPECT_TRUE(GemmIsNative());
#else
  EXPECT_FALSE(GemmIsNative());
#endif
}

}  // namespace
}  // namespace hbf
